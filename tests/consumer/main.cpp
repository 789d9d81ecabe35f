// Consumer check: every public header compiles in a user's project, and the umbrella links.
#include <lbdem/lbdem.hpp>

#include <cstdio>

int main() {
  std::printf("lbdem %d.%d.%d\n", lbdem::version_major, lbdem::version_minor, lbdem::version_patch);
  return lbdem::version_major == LBDEM_VERSION_MAJOR ? 0 : 1;
}
