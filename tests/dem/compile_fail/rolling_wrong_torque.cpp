// Must not compile: a rolling slot whose torque() returns a force vector's type of the wrong
// kind (a scalar) instead of the couple Ang<T, D>.
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Rolling : dem::WithoutParameters {
  template <lbdem::Real T, int D>
  static T torque(const pair<T>&, const dem::NormalContact<T>&, const dem::ContactKinematics<T, D>&,
                  dem::NoHistory&) {
    return T(0);
  }
};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::NoTangential, Rolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
