#pragma once
// Save and load of a DEM system's run-time state (system.hpp's save()/load()), bit for bit:
// every particle array, the walls' positions, velocities and on/off state, the neighbour list
// verbatim with the positions it was built at (so the rebuild test fires at the same step) and
// every per-pair and per-wall-contact array indexed by it (touching flags, last forces,
// tangential/rolling/twisting histories, per-pair torques), the shadow correction's carried
// defects, the skin, the time and the step. Materials, walls' geometry and settings are inputs:
// a restart builds the system from the same inputs and then loads, and a different particle or
// wall count, dimension or real type is refused.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/io/state_io.hpp"

namespace lbdem::dem::detail {

template <class M>
struct SystemCheckpoint {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using vec = typename State::vec;

  static void save(const State& s, io::CheckpointWriter& w, std::string_view prefix) {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    const auto& P = s.particles;
    w.write(n("dim"), std::int32_t{D});
    w.write(n("real"), std::string_view(io::real_type_name<T>()));
    w.write(n("integrator"), std::string_view(State::Integrator::name));
    w.write(n("particles"), static_cast<std::int64_t>(P.size()));
    w.write(n("walls"), static_cast<std::int64_t>(s.walls_.size()));
    for_each_array(s, [&](const std::string& name, auto& a) {
      w.write(n(name), std::span<const typename std::decay_t<decltype(a)>::value_type>(a));
    });
    // walls: the moving parts (a gate's point and velocity, whether it was removed)
    std::vector<vec> point, velocity;
    std::vector<std::uint8_t> active;
    for (const auto& wl : s.walls_)
      point.push_back(wl.point), velocity.push_back(wl.velocity), active.push_back(wl.active);
    io::write_raw(w, n("wall_point"), point);
    io::write_raw(w, n("wall_velocity"), velocity);
    w.write(n("wall_active"), active);
    s.list_.save(w, n("list"));
    for (int d = 0; d < D; ++d) io::write_raw(w, n(message("x_ref", d)), s.x_ref_[std::size_t(d)]);
    io::write_raw(w, n("pair_force"), s.pair_force_);
    save_history(w, n("hist"), s.hist_);
    io::write_raw(w, n("torque_i"), s.torque_i_), io::write_raw(w, n("torque_j"), s.torque_j_);
    io::write_raw(w, n("touching"), s.touching_);
    io::write_raw(w, n("wall_force"), s.wall_force_);
    save_history(w, n("wall_hist"), s.wall_hist_);
    io::write_raw(w, n("wall_touching"), s.wall_touching_);
    std::vector<std::int64_t> ei, ej, ew;
    std::vector<T> de;
    for (const auto& e : s.shadow_events_)
      ei.push_back(e.i), ej.push_back(e.j), ew.push_back(e.wall), de.push_back(e.de);
    w.write(n("shadow_i"), ei), w.write(n("shadow_j"), ej), w.write(n("shadow_wall"), ew);
    w.write(n("shadow_de"), de);
    w.write(n("skin"), s.skin_);
    w.write(n("bandwidth"), static_cast<std::int64_t>(s.bandwidth_));
    w.write(n("checked_dt"), s.checked_dt_);
    w.write(n("time"), s.time_);
    w.write(n("step"), static_cast<std::int64_t>(s.step_));
  }

  static void load(State& s, const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    io::expect_same(r, n("dim"), std::int32_t{D}, "dimension", "system");
    io::expect_same(r, n("real"), std::string_view(io::real_type_name<T>()), "real type", "system");
    io::expect_same(r, n("integrator"), std::string_view(State::Integrator::name), "integrator",
                    "system");
    io::expect_same(r, n("particles"), static_cast<std::int64_t>(s.particles.size()), "particles",
                    "system");
    io::expect_same(r, n("walls"), static_cast<std::int64_t>(s.walls_.size()), "walls", "system");
    for_each_array(s, [&](const std::string& name, auto& a) {
      r.read(n(name), std::span<typename std::decay_t<decltype(a)>::value_type>(a));
    });
    std::vector<vec> point(s.walls_.size()), velocity(s.walls_.size());
    std::vector<std::uint8_t> active(s.walls_.size());
    io::read_raw(r, n("wall_point"), std::span<vec>(point));
    io::read_raw(r, n("wall_velocity"), std::span<vec>(velocity));
    r.read(n("wall_active"), std::span<std::uint8_t>(active));
    for (std::size_t k = 0; k < s.walls_.size(); ++k)
      s.walls_[k].point = point[k], s.walls_[k].velocity = velocity[k],
      s.walls_[k].active = active[k] != 0;
    s.list_.load(r, n("list"));
    for (int d = 0; d < D; ++d) io::read_raw(r, n(message("x_ref", d)), s.x_ref_[std::size_t(d)]);
    io::read_raw(r, n("pair_force"), s.pair_force_);
    load_history(r, n("hist"), s.hist_);
    io::read_raw(r, n("torque_i"), s.torque_i_), io::read_raw(r, n("torque_j"), s.torque_j_);
    io::read_raw(r, n("touching"), s.touching_);
    io::read_raw(r, n("wall_force"), s.wall_force_);
    load_history(r, n("wall_hist"), s.wall_hist_);
    io::read_raw(r, n("wall_touching"), s.wall_touching_);
    const auto ei = r.read_vector<std::int64_t>(n("shadow_i"));
    const auto ej = r.read_vector<std::int64_t>(n("shadow_j"));
    const auto ew = r.read_vector<std::int64_t>(n("shadow_wall"));
    const auto de = r.read_vector<T>(n("shadow_de"));
    require(ej.size() == ei.size() && ew.size() == ei.size() && de.size() == ei.size(),
            "checkpoint shadow-correction events have arrays of different lengths");
    s.shadow_events_.clear();
    for (std::size_t k = 0; k < ei.size(); ++k)
      s.shadow_events_.push_back({index_t(ei[k]), index_t(ej[k]), int(ew[k]), de[k]});
    const auto np = static_cast<std::size_t>(s.list_.pair_count());
    const auto nw = static_cast<std::size_t>(s.particles.size()) * s.walls_.size();
    require(s.list_.start.size() == static_cast<std::size_t>(s.particles.size()) + 1 &&
                s.pair_force_.size() == np && s.touching_.size() == np &&
                s.wall_touching_.size() == nw && s.wall_force_.size() == nw,
            "checkpoint neighbour list and contact arrays do not match the particle count");
    r.read(n("skin"), s.skin_);
    std::int64_t bw = 0, step = 0;
    r.read(n("bandwidth"), bw);
    r.read(n("checked_dt"), s.checked_dt_);
    r.read(n("time"), s.time_);
    r.read(n("step"), step);
    s.bandwidth_ = index_t(bw), s.step_ = long(step);
    s.ready_ = true;  // nothing to rebuild: initialize() would rebuild the list and the forces
  }

 private:
  /// Calls f(name, array) for every per-particle array.
  template <class S, class F>
  static void for_each_array(S& s, F&& f) {
    auto& P = s.particles;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      f(message("x", d), P.x[sd]), f(message("v", d), P.v[sd]), f(message("f", d), P.f[sd]);
      f(message("f_ext", d), P.f_ext[sd]);
    }
    for (int d = 0; d < rot_dim<D>; ++d) {
      const auto sd = std::size_t(d);
      f(message("w", d), P.w[sd]), f(message("t", d), P.t[sd]), f(message("t_ext", d), P.t_ext[sd]);
    }
    f(std::string("radius"), P.radius), f(std::string("mass"), P.mass);
    f(std::string("inertia"), P.inertia), f(std::string("inv_mass"), P.inv_mass);
    f(std::string("inv_inertia"), P.inv_inertia), f(std::string("material"), P.material);
  }
  template <class H>
  static void save_history(io::CheckpointWriter& w, const std::string& name, const H& h) {
    io::write_raw(w, name + "/tangential", h.tangential);
    io::write_raw(w, name + "/rolling", h.rolling);
    io::write_raw(w, name + "/twisting", h.twisting);
  }
  template <class H>
  static void load_history(const io::CheckpointReader& r, const std::string& name, H& h) {
    io::read_raw(r, name + "/tangential", h.tangential);
    io::read_raw(r, name + "/rolling", h.rolling);
    io::read_raw(r, name + "/twisting", h.twisting);
  }
};

}  // namespace lbdem::dem::detail
