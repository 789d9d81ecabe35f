// libFuzzer harness: io::parse_vtk (read_vtk's parser: XML, ascii and inline-binary DataArrays),
// and the accessors a test uses on what it returns.
#include "fuzz_util.hpp"
#include "lbdem/io/vtk_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lbdem_fuzz::accept_input_errors([&] {
    const lbdem::io::VtkFile f = lbdem::io::parse_vtk(lbdem_fuzz::text(data, size));
    for (const auto& a : f.arrays) {
      lbdem_fuzz::check(a.components >= 1, "an array has a component");
      lbdem_fuzz::check(a.tuples() * static_cast<std::size_t>(a.components) == a.values.size(),
                        "whole tuples");
    }
    (void)f.piece().attribute("Extent");
  });
  return 0;
}
