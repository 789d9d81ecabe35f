// libFuzzer harness: io::Json::parse. What parses must dump and parse back to an equal value
// (numbers finite, integers exact), in both the pretty and the one-line form.
#include <cmath>

#include "fuzz_util.hpp"
#include "lbdem/io/json.hpp"

namespace {
using lbdem::io::Json;
void check_finite(const Json& j) {
  if (j.is_number()) lbdem_fuzz::check(std::isfinite(j.as_double()), "numbers are finite");
  if (j.is_array() || j.is_object()) {
    for (std::size_t k = 0; k < j.size(); ++k) {
      check_finite(j.is_array() ? j[k] : j.at(j.keys()[k]));
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lbdem_fuzz::accept_input_errors([&] {
    const Json j = Json::parse(lbdem_fuzz::text(data, size));
    check_finite(j);
    lbdem_fuzz::check(Json::parse(j.dump()) == j, "pretty dump parses back to the same value");
    lbdem_fuzz::check(Json::parse(j.dump(-1)) == j, "one-line dump parses back");
  });
  return 0;
}
