// Must not compile: a twisting slot without torque().
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Twist : dem::WithoutParameters {};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::NoTangential, dem::NoRolling, Twist>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
