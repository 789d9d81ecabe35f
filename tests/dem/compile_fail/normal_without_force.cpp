// Must not compile: a normal slot with parameters but no force() (the message names what the
// slot must provide).
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Spring : dem::WithoutParameters {
  static constexpr double exponent = 1;
};
int main() {
  using Law = dem::ContactLaw<Spring, dem::NoDamping, dem::NoTangential, dem::NoRolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
