// Must not compile: Tsuji's dashpot is calibrated for a Hertzian law, not for a linear spring.
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::TsujiDamping, dem::LinearHistory, dem::NoRolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
