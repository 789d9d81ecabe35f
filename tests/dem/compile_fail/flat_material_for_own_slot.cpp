// Must not compile: a slot without from(dem::Material) cannot read the flat material record; the
// law's own MaterialOf<Law, T> must be given.
#include "lbdem/dem.hpp"
namespace dem = lbdem::dem;
struct Rolling {
  template <lbdem::Real T>
  struct params {
    T friction = T(0);
  };
  template <lbdem::Real T>
  using pair = params<T>;
  template <lbdem::Real T>
  static pair<T> mix(const params<T>& a, const params<T>&) {
    return a;
  }
  template <lbdem::Real T>
  static void check(const params<T>&, int) {}
  template <lbdem::Real T, int D>
  static dem::Ang<T, D> torque(const pair<T>&, const dem::NormalContact<T>&,
                               const dem::ContactKinematics<T, D>&, dem::NoHistory&) {
    return dem::Ang<T, D>::Zero();
  }
};
int main() {
  using Law = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::NoTangential, Rolling>;
  dem::System<dem::Model<double, 3, Law>> s(dem::Domain<double, 3>{});
  dem::Material<double> m;
  m.stiffness = 1;
  return s.add_material(m);
}
