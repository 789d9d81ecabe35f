// libFuzzer harness: cg::read_snapshot (the lbdem-cg particles and contacts CSV files). The input
// is a particles file, optionally followed by a line "--- contacts" and a contacts file, read as
// 2D and as 3D (one of them refuses the file for its 'z' column or the lack of one).
#include <cstring>

#include "fuzz_util.hpp"
#include "lbdem/cg/snapshot.hpp"

namespace {
template <int D>
void read(const std::string& particles, const std::string& contacts) {
  const auto s = lbdem::cg::read_snapshot<D>(particles, contacts);
  lbdem_fuzz::check(s.m.size() == s.r.size() && s.x[D - 1].size() == s.r.size(),
                    "particle arrays agree");
  for (const auto i : s.ci) lbdem_fuzz::check(i >= 0 && i < s.particles(), "i names a particle");
  for (const auto j : s.cj) lbdem_fuzz::check(j >= -1 && j < s.particles(), "j: wall or particle");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = lbdem_fuzz::text(data, size);
  constexpr std::string_view mark = "\n--- contacts\n";
  const void* at = memmem(in.data(), in.size(), mark.data(), mark.size());
  const std::size_t cut =
      at ? static_cast<std::size_t>(static_cast<const char*>(at) - in.data()) : in.size();
  const auto particles = lbdem_fuzz::as_file(in.substr(0, cut), "particles.csv").string();
  const std::string contacts =
      at ? lbdem_fuzz::as_file(in.substr(cut + mark.size()), "contacts.csv").string() : "";
  lbdem_fuzz::accept_input_errors([&] { read<2>(particles, contacts); });
  lbdem_fuzz::accept_input_errors([&] { read<3>(particles, contacts); });
  return 0;
}
