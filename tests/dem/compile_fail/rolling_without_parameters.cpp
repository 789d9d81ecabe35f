// Must not compile: a rolling slot that declares no parameters.
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Rolling {
  template <lbdem::Real T, int D>
  static dem::Ang<T, D> torque(const int&, const dem::NormalContact<T>&,
                               const dem::ContactKinematics<T, D>&, dem::NoHistory&) {
    return dem::Ang<T, D>::Zero();
  }
};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::NoTangential, Rolling>;
  return Law::lever_arm == dem::LeverArm::radius ? 1 : 0;
}
