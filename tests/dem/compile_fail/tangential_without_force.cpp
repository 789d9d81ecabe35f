// Must not compile: a tangential slot without force().
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Friction : dem::WithoutParameters {};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::NoDamping, Friction, dem::NoRolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
