// Must not compile: a damping slot without coefficient().
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Dashpot : dem::WithoutParameters {};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, Dashpot, dem::NoTangential, dem::NoRolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
