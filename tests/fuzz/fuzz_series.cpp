// libFuzzer harness: cg::read_series (the lbdem-cg series index: t, particles[, contacts]).
#include "fuzz_util.hpp"
#include "lbdem/cg/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lbdem_fuzz::as_file(lbdem_fuzz::text(data, size), "series.csv").string();
  lbdem_fuzz::accept_input_errors([&] {
    const auto series = lbdem::cg::read_series(path);
    lbdem_fuzz::check(!series.empty(), "a series lists a snapshot");
    for (std::size_t k = 1; k < series.size(); ++k)
      lbdem_fuzz::check(series[k].t > series[k - 1].t, "times increase");
  });
  return 0;
}
