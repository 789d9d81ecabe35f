// System set-up, guards, neighbour list and integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "lbdem/dem.hpp"

namespace dem = lbdem::dem;
using V2 = lbdem::Vec<double, 2>;
using V3 = lbdem::Vec<double, 3>;
using Sys3 = dem::System<dem::Model<double, 3, dem::PaperLaw>>;
using Sys2 = dem::System<dem::Model<double, 2, dem::PaperLaw>>;

namespace {
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}
dem::Material<double> glass() {
  dem::Material<double> m;
  m.stiffness = 1e4, m.density = 2500, m.restitution = 0.5, m.friction = 0.28;
  return m;
}
dem::Domain<double, 3> box3(double L) {
  dem::Domain<double, 3> d;
  d.lo = V3::Zero(), d.hi = V3::Constant(L);
  return d;
}
}  // namespace

TEST(DemSystem, BadParticleInputNamesValueAndRange) {
  Sys3 s(box3(1));
  const int m = s.add_material(glass());
  EXPECT_NE(error_of([&] {
              s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), -0.01, m);
            }).find("radius = -0.01 must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), 0.01, m, -2.0);
            }).find("mass = -2 must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), 0.01, 7);
            }).find("material id = 7 is not defined"),
            std::string::npos);
  EXPECT_THROW(s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), -0.01, m), lbdem::InputError);
}

TEST(DemSystem, HookeNeedsStiffness) {
  Sys3 s(box3(1));
  dem::Material<double> m;
  EXPECT_NE(error_of([&] {
              s.add_material(m);
            }).find("stiffness = 0 must be > 0 for the Hooke normal law"),
            std::string::npos);
}

TEST(DemSystem, OverlappingStartAndOutsideDomainAreInputErrors) {
  {
    Sys3 s(box3(1));
    const int m = s.add_material(glass());
    s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), 0.01, m);
    s.add_particle(V3(0.515, 0.5, 0.5), V3::Zero(), 0.01, m);
    const auto msg = error_of([&] { s.step(1e-6); });
    EXPECT_NE(msg.find("particles 0 and 1 overlap at the start by 0.5"), std::string::npos) << msg;
    EXPECT_THROW(s.initialize(), lbdem::InputError);
  }
  {
    Sys3 s(box3(1));
    const int m = s.add_material(glass());
    s.add_particle(V3(0.5, 1.5, 0.5), V3::Zero(), 0.01, m);
    const auto msg = error_of([&] { s.initialize(); });
    EXPECT_NE(msg.find("particle 0 at (0.5, 1.5, 0.5) is outside the domain"), std::string::npos)
        << msg;
  }
}

TEST(DemSystem, TimeStepGuard) {
  Sys3 s(box3(1));
  const int m = s.add_material(glass());
  s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), 0.01, m);
  s.add_particle(V3(0.53, 0.5, 0.5), V3::Zero(), 0.01, m);
  const auto lim = s.step_limits();
  const double mass = 2500 * 4.0 / 3 * std::numbers::pi * 1e-6;
  const double zeta = dem::damping_ratio_from_restitution(0.5);
  const double w0 = std::sqrt(1e4 / (mass / 2));
  EXPECT_NEAR(lim.contact_time, std::numbers::pi / (w0 * std::sqrt(1 - zeta * zeta)), 1e-12);
  EXPECT_NEAR(lim.stable_step, 2 * (std::sqrt(1 + zeta * zeta) - zeta) / w0, 1e-12);
  const auto msg = error_of([&] { s.step(1.01 * lim.stable_step); });
  EXPECT_NE(msg.find("exceeds the stable limit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("allowed range (0, "), std::string::npos) << msg;
  std::string warned;
  auto old = lbdem::set_warning_handler([&](const std::string& w) { warned = w; });
  s.step(lim.contact_time / 10);
  EXPECT_NE(warned.find("above t_c/20"), std::string::npos) << warned;
  warned.clear();
  s.step(lim.contact_time / 25);
  EXPECT_TRUE(warned.empty()) << warned;
  lbdem::set_warning_handler(old);
}

TEST(DemSystem, LeavingTheDomainStopsWithIdAndPosition) {
  Sys3 s(box3(1));
  const int m = s.add_material(glass());
  s.add_particle(V3(0.5, 0.5, 0.98), V3(0, 0, 10), 0.01, m);
  s.settings.check_interval = 1;
  try {
    s.run(1e-4, 100);
    FAIL() << "no error";
  } catch (const lbdem::StabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 0 at (0.5, 0.5, 1.0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("left the domain"), std::string::npos);
  }
}

TEST(DemSystem, ExcessiveOverlapStops) {
  Sys3 s(box3(1));
  dem::Material<double> soft = glass();
  soft.stiffness = 1.0;
  const int m = s.add_material(soft);
  s.add_particle(V3(0.4, 0.5, 0.5), V3(5, 0, 0), 0.01, m);
  s.add_particle(V3(0.421, 0.5, 0.5), V3(-5, 0, 0), 0.01, m);
  s.settings.check_interval = 1;
  s.settings.warn_small_step = false;
  const auto msg = error_of([&] { s.run(1e-5, 200); });
  EXPECT_NE(msg.find("overlap / radius"), std::string::npos) << msg;
}

TEST(DemSystem, NonFiniteStateStops) {
  Sys3 s(box3(1));
  const int m = s.add_material(glass());
  s.add_particle(V3(0.5, 0.5, 0.5), V3::Zero(), 0.01, m);
  s.settings.check_interval = 1;
  s.particles.set_external_force(0, V3(std::nan(""), 0, 0));
  const auto msg = error_of([&] { s.run(1e-6, 2); });
  EXPECT_NE(msg.find("particle 0: non-finite"), std::string::npos) << msg;
}

// The Verlet list holds every pair within R_i + R_j + skin, periodic images included.
TEST(DemNeighbors, MatchesBruteForceWithPeriodicAxes) {
  dem::Domain<double, 3> d;
  d.lo = V3::Zero(), d.hi = V3(1.0, 0.8, 0.6);
  d.periodic = {true, true, false};
  Sys3 s(d);
  const int m = s.add_material(glass());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 400; ++i) {
    const V3 x(u(rng) * 1.0, u(rng) * 0.8, 0.05 + u(rng) * 0.5);
    bool ok = true;
    for (lbdem::index_t k = 0; k < s.particles.size() && ok; ++k) {
      V3 dx = x - s.particles.position(k);
      for (int a = 0; a < 2; ++a) dx[a] -= d.length(a) * std::nearbyint(dx[a] / d.length(a));
      ok = dx.norm() > 0.05;
    }
    if (ok) s.add_particle(x, V3::Zero(), 0.02 + 0.005 * u(rng), m);
  }
  s.settings.skin = 0.01;
  s.initialize();
  const auto& nl = s.neighbors();
  long expected = 0;
  for (lbdem::index_t i = 0; i < s.particles.size(); ++i)
    for (lbdem::index_t j = i + 1; j < s.particles.size(); ++j) {
      V3 dx = s.particles.position(i) - s.particles.position(j);
      for (int a = 0; a < 2; ++a) dx[a] -= d.length(a) * std::nearbyint(dx[a] / d.length(a));
      const double cut = s.particles.radius[size_t(i)] + s.particles.radius[size_t(j)] + 0.01;
      if (dx.norm() < cut) {
        ++expected;
        bool found = false;
        for (auto k = nl.start[size_t(i)]; k < nl.start[size_t(i + 1)]; ++k)
          found |= nl.partner[size_t(k)] == j;
        EXPECT_TRUE(found) << i << "-" << j;
      }
    }
  EXPECT_EQ(nl.pair_count(), expected);
}

// The particle arrays' buffers start at different offsets within a 4 KiB page (so that the
// integrator's ~20 streams do not share one L1 set) and still convert to and from std::vector.
TEST(DemSoaArray, BuffersAreStaggeredAndConvert) {
  std::vector<dem::SoaArray<double>> arrays(20);
  std::set<std::uintptr_t> offsets;
  for (auto& a : arrays) {
    a.assign(100000, 1.0);  // large: would be page-aligned mmap buffers with std::allocator
    const auto addr = reinterpret_cast<std::uintptr_t>(a.data());
    EXPECT_EQ(addr % 64, 0u);
    offsets.insert(addr % 4096);
  }
  EXPECT_EQ(offsets.size(), arrays.size());
  const std::vector<double> plain = arrays[0];
  EXPECT_EQ(plain.size(), 100000u);
  dem::SoaArray<double> back;
  back = std::vector<double>{1.0, 2.0, 3.0};
  EXPECT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2], 3.0);
}
