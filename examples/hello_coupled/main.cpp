// hello_coupled: a glass bead settling in a box of oil, the shortest complete lbdem run. Copy it.
#include <cstdio>

#include "lbdem/io/series.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/solver/output.hpp"

using namespace lbdem;
using Model =
    solver::Model<double, lattice::D3Q19, lbm::TRT<lattice::D3Q19, double>, lbm::AA, dem::PaperLaw,
                  coupling::Psm<coupling::PlaneCut, coupling::WeightLinear>>;

int main() {
  solver::Scene<3> scene;           // SI units throughout
  scene.size = {0.02, 0.02, 0.04};  // box (m)
  scene.walls();                    // no-slip walls on all six faces
  scene.fluid = {970, 0.1};         // density (kg/m^3), viscosity (Pa s)
  scene.diameter = 0.004, scene.cells_per_diameter = 8;
  scene.velocity = 0.05, scene.u_lattice = 0.05;  // expected speed and its lattice speed
  solver::Solver<Model> s(scene);

  dem::Material<double> glass;
  glass.density = 2500, glass.stiffness = 50, glass.restitution = 0.5, glass.friction = 0.3;
  const int m = s.dem().add_material(glass);
  s.dem().add_box(Vec<double, 3>::Zero(), Vec<double, 3>(0.02, 0.02, 0.04), m);  // DEM walls
  s.dem().add_particle({0.01, 0.01, 0.03}, Vec<double, 3>::Zero(), 0.002, m);
  s.gravity = {0, 0, -9.81};

  io::Series particles("hello_out", "particles", ".vtp"), fluid("hello_out", "fluid", ".vti");
  for (long step = 0; s.time() < 0.4; ++step) {
    if (step % 200 == 0) {
      particles.write(s.time(), [&](const auto& path) { solver::write_particles(s, path); });
      fluid.write(s.time(), [&](const auto& path) { solver::write_fluid(s, path); });
      std::printf("t = %.3f s  z = %.4f m  v = %.4f m/s\n", s.time(), s.dem().particles.x[2][0],
                  s.dem().particles.v[2][0]);
    }
    s.step();
  }
  return 0;
}
