// libFuzzer harness: io::CheckpointReader (open, validate, and read records of each type). The
// seed corpus holds checkpoints of kind "lbdem-fuzz" written by io::CheckpointWriter.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "lbdem/io/checkpoint.hpp"

namespace {
template <class T>
void try_read(const lbdem::io::CheckpointReader& r, const char* name) {
  lbdem_fuzz::accept_input_errors([&] {
    const std::vector<T> v = r.read_vector<T>(name);
    lbdem_fuzz::check(v.size() == r.count(name), "a record reads its count");
  });
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lbdem_fuzz::as_file(lbdem_fuzz::text(data, size), "state.ckp");
  lbdem_fuzz::accept_input_errors([&] {
    const lbdem::io::CheckpointReader r(path, "lbdem-fuzz");
    for (const char* name : {"step", "f", "ids", "label", "x"}) {
      if (!r.has(name)) continue;
      try_read<double>(r, name);
      try_read<float>(r, name);
      try_read<std::int64_t>(r, name);
      try_read<std::uint32_t>(r, name);
      try_read<std::uint8_t>(r, name);
      try_read<char>(r, name);
      lbdem_fuzz::accept_input_errors([&] { (void)r.read_string(name); });
    }
  });
  return 0;
}
