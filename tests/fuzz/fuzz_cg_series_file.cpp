// libFuzzer harness: cg::study::SeriesReader (the binary CG field series of `lbdem-cg study`):
// open, and read the header, the first frames and their times.
#include <algorithm>

#include "fuzz_util.hpp"
#include "lbdem/cg/study/series_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lbdem_fuzz::as_file(lbdem_fuzz::text(data, size), "series.cgs");
  lbdem_fuzz::accept_input_errors([&] {
    lbdem::cg::study::SeriesReader r(path);
    const auto& h = r.header();
    lbdem_fuzz::check(h.dim == 2 || h.dim == 3, "the dimension is 2 or 3");
    lbdem_fuzz::check(h.names.size() == h.undefined_if.size(), "a flag mask per field");
    lbdem_fuzz::check(r.frames() >= 0, "frames are counted");
    for (lbdem::index_t k = 0; k < std::min<lbdem::index_t>(r.frames(), 3); ++k) {
      lbdem::cg::FieldTable t;
      (void)r.read(k, t);
      lbdem_fuzz::check(
          t.n == h.rves() && t.columns() == static_cast<lbdem::index_t>(h.names.size()),
          "a frame fills the table");
      (void)r.time(k);
    }
  });
  return 0;
}
