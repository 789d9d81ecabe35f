// libFuzzer harness: io::CommandLine::parse. The input is the argument list, one argument per
// line; the options cover every bindable type and a choice.
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "lbdem/io/cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(lbdem_fuzz::text(data, size));
  std::vector<std::string> args{"fuzz_cli"};
  std::size_t b = 0;
  while (b <= in.size()) {
    const std::size_t e = std::min(in.find('\n', b), in.size());
    args.push_back(in.substr(b, e - b));
    b = e + 1;
  }
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());

  double re = 100;
  float cfl = 0.5f;
  int n = 8;
  long steps = 1000;
  long long seed = 1;
  unsigned threads = 1;
  std::size_t cells = 64;
  bool vtk = false;
  std::string out = "out", collision = "bgk";
  lbdem::io::CommandLine cli("fuzz_cli", "every option type");
  cli.option("--re", re, "a double")
      .option("--cfl", cfl, "a float")
      .option("--n", n, "an int")
      .option("--steps", steps, "a long")
      .option("--seed", seed, "a long long")
      .option("--threads", threads, "an unsigned")
      .option("--cells", cells, "a size_t")
      .option("--vtk", vtk, "a bool")
      .option("--out", out, "a string")
      .choice("--collision", collision, {"bgk", "trt", "mrt"}, "a choice");
  lbdem_fuzz::accept_input_errors([&] {
    std::ostringstream help;
    if (!cli.parse(static_cast<int>(argv.size()), argv.data(), help)) {
      lbdem_fuzz::check(!help.str().empty(), "--help prints the help");
      return;
    }
    lbdem_fuzz::check(std::isfinite(re) && std::isfinite(cfl), "numbers are finite");
    lbdem_fuzz::check(collision == "bgk" || collision == "trt" || collision == "mrt",
                      "a choice is one of its values");
    (void)cli.to_json().dump();
  });
  return 0;
}
