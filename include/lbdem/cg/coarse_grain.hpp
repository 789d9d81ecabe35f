#pragma once
// CoarseGrain<Real, D, Coordinates, Kernel, Fields>: the three orthogonal policies of
// MercuryDPM's CG (which axes are resolved, how a particle spreads, what is evaluated) over a
// regular grid of RVEs. One call bins every particle and every contact line into the grid
// (scatter through the grid as a cell list: O(particles + contacts + RVEs)), lets the kernel
// turn sums into densities and evaluates the field set.
//
// Periodic axes wrap particles and contact lines around; a Lees–Edwards boundary (grid.hpp) shifts
// and moves the images across one of them, for sheared periodic cells.
//
// Threads: the particles and the contacts are split, in index order, into a fixed number of
// chunks (set_partial_sums, 4 by default), each scattered into its own copy of the raw grid, and
// the copies are summed in chunk order: the result is bitwise the same on any number of threads
// (the chunks, not the threads, set the order of the additions). It costs that many copies of
// the raw grid (kept between calls, so a snapshot series allocates once) and uses at most that
// many threads in the scatter; set_partial_sums(0) takes one chunk per thread instead, whose
// sums then change in the last bits with the thread count.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lbdem/cg/coordinates.hpp"
#include "lbdem/cg/fields.hpp"
#include "lbdem/cg/kernels.hpp"
#include "lbdem/cg/raw.hpp"
#include "lbdem/cg/view.hpp"
#include "lbdem/core/parallel.hpp"

namespace lbdem::cg {

template <Real T, int D, class Coordinates, class Kernel, class Fields = StandardFields>
class CoarseGrain {
  static_assert(D == 2 || D == 3, "lbdem::cg::CoarseGrain: D must be 2 (disks) or 3 (spheres)");
  static_assert(CoordinatesPolicy<Coordinates>,
                "lbdem::cg::CoarseGrain: Coordinates must be a coordinates policy such as "
                "cg::XYZ, cg::XZ, cg::Z or cg::Bulk (an Axes<D, mask>)");
  static_assert(Coordinates::dim == D,
                "lbdem::cg::CoarseGrain: the coordinates policy is for another dimension: use "
                "XYZ/XY/XZ/YZ/X/Y/Z/Bulk for 3D particles and XY2/X2/Y2/Bulk2 for 2D disks");
  static_assert(KernelPolicy<Kernel, D>,
                "lbdem::cg::CoarseGrain: Kernel must provide name, validate(grid, max_radius), "
                "particle(grid, x, r, visit), segment(grid, p, q, visit) and "
                "finalize(grid, raw, ncomp) (see cg/kernels.hpp: Box, Lucy, Gauss)");
  static_assert(FieldSetPolicy<Fields, D>,
                "lbdem::cg::CoarseGrain: Fields must provide name, a Params type and "
                "static FieldTable evaluate(const RawFields<D>&, const Params&) "
                "(see cg/fields.hpp: StandardFields, RheologyFields)");

 public:
  using L = RawLayout<D>;
  using Params = typename Fields::Params;

  /// Domain [lo, hi] (resolved axes split into cells of about `cell`), kernel and field params.
  CoarseGrain(const Point<D>& lo, const Point<D>& hi, double cell, Kernel kernel = {},
              Params params = {})
      : kernel_(kernel), params_(params) {
    raw_.grid = Grid<D>::make(lo, hi, Coordinates::mask, cell);
  }

  /// Periodic axes (bit a: axis a), e.g. 0b011 for a slab periodic in x and y.
  CoarseGrain& set_periodic(unsigned mask) {
    require(mask < (1u << D), "cg::CoarseGrain: periodic mask ", mask, " names an axis beyond ", D,
            " dimensions");
    raw_.grid.periodic = mask;
    return *this;
  }

  /// A sheared periodic boundary (both of its axes periodic), e.g. {.gradient = 2, .flow = 0,
  /// .offset = U t, .velocity = U} for a cell sheared at rate U / L_z; LeesEdwards{} removes it.
  CoarseGrain& set_lees_edwards(const LeesEdwards& shear) {
    raw_.grid.shear = shear;
    return *this;
  }

  /// Chunks of the scatter (see the header): n > 0 fixed, bitwise reproducible on any number of
  /// threads; 0: one per thread.
  CoarseGrain& set_partial_sums(int n) {
    require(n >= 0, "cg::CoarseGrain: partial sums = ", n, " must be >= 0 (0: one per thread)");
    partial_sums_ = n;
    return *this;
  }
  [[nodiscard]] int partial_sums() const { return partial_sums_; }

  [[nodiscard]] const Grid<D>& grid() const { return raw_.grid; }
  [[nodiscard]] const RawFields<D>& raw() const { return raw_; }
  [[nodiscard]] const Kernel& kernel() const { return kernel_; }
  [[nodiscard]] const Params& params() const { return params_; }
  void set_params(const Params& p) { params_ = p; }

  /// Bins particles and contacts and evaluates the field set.
  template <class Index>
  FieldTable compute(const ParticleView<T, D>& p, const ContactView<T, D, Index>& c) {
    bin(p, c);
    return Fields::evaluate(raw_, params_);
  }
  FieldTable compute(const ParticleView<T, D>& p) { return compute(p, ContactView<T, D>{}); }

  /// Fills raw() only (densities after the kernel's finalize step).
  template <class Index>
  void bin(const ParticleView<T, D>& p, const ContactView<T, D, Index>& c) {
    p.validate();
    c.validate(p.n);
    raw_.grid.validate_shear();
    double rmax = 0;
    for (index_t k = 0; k < p.n; ++k) {
      const double r = p.radius[k];
      require(std::isfinite(r) && r > 0, "cg: particle ", k, " has radius ", r,
              ", it must be finite and > 0");
      rmax = std::max(rmax, r);
    }
    kernel_.validate(raw_.grid, rmax);
    const Grid<D>& g = raw_.grid;
    const index_t ncell = g.size();
    const int nt = partial_sums_ > 0 ? partial_sums_ : thread_count();  // chunks
    buffers_.resize(static_cast<std::size_t>(nt));
    for (auto& b : buffers_) b.assign(static_cast<std::size_t>(ncell * L::size), 0.0);

    // Force-carrying particle-particle contacts per particle (Z_c).
    ncontacts_.assign(static_cast<std::size_t>(p.n), 0.0);
    for (index_t k = 0; k < c.n; ++k) {
      const auto j = static_cast<index_t>(c.j[k]);
      if (j < 0) continue;
      bool loaded = false;
      for (int a = 0; a < D; ++a)
        loaded = loaded || c.force.c[a][k] != T(0) ||
                 (!c.force_extra.empty() && c.force_extra.c[a][k] != T(0));
      if (!loaded) continue;
      ncontacts_[static_cast<std::size_t>(c.i[k])] += 1;
      ncontacts_[static_cast<std::size_t>(j)] += 1;
    }

    // Chunk b: particles [n b/nt, n (b+1)/nt), then contacts likewise, into buffers_[b].
    parallel_for(0, nt, [&](index_t b) {
      double* buf = buffers_[static_cast<std::size_t>(b)].data();
      for (index_t k = p.n * b / nt; k < p.n * (b + 1) / nt; ++k) {
        Point<D> x;
        std::array<double, D> v0;
        for (int a = 0; a < D; ++a) {
          x[a] = p.x.c[a][k];
          v0[a] = p.v.c[a][k];
        }
        const double r = p.radius[k], m = p.mass[k], vol = geom::ball_measure<D>(r);
        const double nc = ncontacts_[static_cast<std::size_t>(k)];
        const double dv = wrap(g, x);  // Lees–Edwards: the wrapped image moves differently
        images(g, x, x, kernel_.reach(r), [&](const Point<D>& s, int sheared) {
          Point<D> xi = x;
          std::array<double, D> v = v0;
          for (int a = 0; a < D; ++a) xi[a] += s[a];
          if (g.shear.active()) v[g.shear.flow] += dv + sheared * g.shear.velocity;
          double v2 = 0;
          for (int a = 0; a < D; ++a) v2 += v[a] * v[a];
          kernel_.particle(g, xi, r, [&](index_t cell, double w) {
            double* q = buf + cell * L::size;
            q[L::vol] += vol * w;
            q[L::mass] += m * w;
            q[L::num] += w;
            q[L::rad] += r * w;
            q[L::contacts] += nc * w;
            q[L::nv2] += v2 * w;
            const double mw = m * w;
            for (int a = 0; a < D; ++a) {
              q[L::mom + a] += mw * v[a];
              q[L::nv + a] += v[a] * w;
              q[L::nx + a] += xi[a] * w;
              q[L::mx + a] += mw * xi[a];
              for (int b = 0; b < D; ++b) {
                q[L::mvv + a * D + b] += mw * v[a] * v[b];
                q[L::nxx + a * D + b] += xi[a] * xi[b] * w;
                q[L::mxx + a * D + b] += mw * xi[a] * xi[b];
                q[L::nvx + a * D + b] += v[a] * xi[b] * w;
                q[L::mvx + a * D + b] += mw * v[a] * xi[b];
              }
            }
          });
        });
      }
      for (index_t k = c.n * b / nt; k < c.n * (b + 1) / nt; ++k) {
        const auto i = static_cast<index_t>(c.i[k]);
        const auto j = static_cast<index_t>(c.j[k]);
        const double bs = c.branch_to_contact ? -1.0 : 1.0;
        Point<D> cp, f;
        for (int a = 0; a < D; ++a) {
          // No contact point: x_i minus the branch x_i - c.
          cp[a] = !c.point.empty() ? static_cast<double>(c.point.c[a][k])
                                   : static_cast<double>(p.x.c[a][i]) -
                                         bs * static_cast<double>(c.branch_i.c[a][k]);
          f[a] = c.force.c[a][k];
          if (!c.force_extra.empty()) f[a] += c.force_extra.c[a][k];
        }
        line(g, buf, cp, f, branch(g, p, c.branch_i, bs, i, k, cp), 1.0);
        if (j >= 0) line(g, buf, cp, f, branch(g, p, c.branch_j, bs, j, k, cp), -1.0);
      }
    });
    // Sum the chunks' copies into the first, in chunk order, in parallel over cells.
    std::vector<double>& out = buffers_[0];
    if (nt > 1)
      parallel_for(0, ncell * L::size, [&](index_t q) {
        double s = out[static_cast<std::size_t>(q)];
        for (int t = 1; t < nt; ++t) s += buffers_[static_cast<std::size_t>(t)][q];
        out[static_cast<std::size_t>(q)] = s;
      });
    raw_.data.swap(out);
    kernel_.finalize(g, raw_.data, L::size);
  }

 private:
  /// Branch vector from the contact point to a particle centre: given, or from the positions
  /// (nearest periodic image, Lees–Edwards shift included).
  static Point<D> branch(const Grid<D>& g, const ParticleView<T, D>& p,
                         const StridedVec<T, D>& given, double sign, index_t particle, index_t k,
                         const Point<D>& cp) {
    Point<D> b;
    if (!given.empty()) {
      for (int a = 0; a < D; ++a) b[a] = sign * static_cast<double>(given.c[a][k]);
      return b;
    }
    for (int a = 0; a < D; ++a) b[a] = static_cast<double>(p.x.c[a][particle]) - cp[a];
    if (g.shear.active()) {
      const int ga = g.shear.gradient;
      const double n = std::nearbyint(b[ga] / g.length(ga));
      b[ga] -= n * g.length(ga);
      b[g.shear.flow] -= n * g.shear.offset;
    }
    for (int a = 0; a < D; ++a)
      if (g.is_periodic(a) && a != g.shear.gradient)
        b[a] -= g.length(a) * std::nearbyint(b[a] / g.length(a));
    return b;
  }

  /// Moves x into [lo, hi) along periodic axes. Returns the velocity of the wrapped image along
  /// the Lees–Edwards flow axis relative to the given point's (0 without a sheared boundary).
  static double wrap(const Grid<D>& g, Point<D>& x) {
    double dv = 0;
    if (g.shear.active()) {
      const int ga = g.shear.gradient;
      const double len = g.length(ga), n = std::floor((x[ga] - g.lo[ga]) / len);
      x[ga] -= n * len;
      x[g.shear.flow] -= n * g.shear.offset;
      dv = -n * g.shear.velocity;
    }
    for (int a = 0; a < D; ++a)
      if (g.is_periodic(a) && a != g.shear.gradient) {
        const double len = g.length(a);
        x[a] -= len * std::floor((x[a] - g.lo[a]) / len);
      }
    return dv;
  }

  /// Periodic shifts k (in lengths) along one axis that make [a0 - reach, a1 + reach] overlap
  /// [lo, hi); at most 4.
  static int axis_shifts(const Grid<D>& g, int a, double a0, double a1, double reach,
                         std::array<int, 4>& ks) {
    const double len = g.length(a);
    const auto kc = static_cast<int>(-std::floor((0.5 * (a0 + a1) - g.lo[a]) / len));
    int n = 0;
    for (int k = kc - 2; k <= kc + 2 && n < 4; ++k)
      if (a1 + reach + k * len >= g.lo[a] && a0 - reach + k * len < g.hi[a]) ks[n++] = k;
    return n;
  }

  /// Calls f(shift applied to [p, q], sheared) for each periodic image (the original included)
  /// that the object spanning [p, q] (grown by `reach`) overlaps; `sheared` is the image's index
  /// k across the Lees–Edwards gradient axis (the image moves at k × shear velocity along flow).
  template <class F>
  static void images(const Grid<D>& g, const Point<D>& p, const Point<D>& q, double reach, F&& f) {
    const int ga = g.shear.active() ? g.shear.gradient : -1;
    std::array<int, 4> kg{0, 0, 0, 0};
    int ng = 1;
    if (ga >= 0) ng = axis_shifts(g, ga, std::min(p[ga], q[ga]), std::max(p[ga], q[ga]), reach, kg);
    const double off = ga >= 0 ? g.shear_offset() : 0.0;
    for (int ig = 0; ig < ng; ++ig) {
      Point<D> base{};
      if (ga >= 0) {
        base[ga] = kg[ig] * g.length(ga);
        base[g.shear.flow] = kg[ig] * off;
      }
      std::array<std::array<int, 4>, D> ks{};
      std::array<int, D> ns{};
      int total = 1;
      for (int a = 0; a < D; ++a) {
        ns[a] = 1;
        if (a != ga && g.is_periodic(a))
          ns[a] = axis_shifts(g, a, std::min(p[a], q[a]) + base[a], std::max(p[a], q[a]) + base[a],
                              reach, ks[a]);
        total *= ns[a];
      }
      for (int combo = 0; combo < total; ++combo) {
        Point<D> s = base;
        int rest = combo;
        for (int a = 0; a < D; ++a) {
          s[a] += ks[a][rest % ns[a]] * g.length(a);
          rest /= ns[a];
        }
        f(s, kg[ig]);
      }
    }
  }

  /// Contact line from the contact point to a particle centre, carrying sign * f ⊗ b.
  void line(const Grid<D>& g, double* buf, Point<D> cp, const Point<D>& f, const Point<D>& b,
            double sign) const {
    wrap(g, cp);
    Point<D> q;
    for (int a = 0; a < D; ++a) q[a] = cp[a] + b[a];
    std::array<double, D * D> fb;
    for (int a = 0; a < D; ++a)
      for (int e = 0; e < D; ++e) fb[a * D + e] = sign * f[a] * b[e];
    images(g, cp, q, kernel_.reach(0.0), [&](const Point<D>& s, int) {
      Point<D> ps = cp, qs = q;
      for (int a = 0; a < D; ++a) ps[a] += s[a], qs[a] += s[a];
      kernel_.segment(g, ps, qs, [&](index_t cell, double w) {
        double* out = buf + cell * L::size + L::sc;
        for (int k = 0; k < D * D; ++k) out[k] += fb[k] * w;
      });
    });
  }

  Kernel kernel_;
  Params params_;
  RawFields<D> raw_;
  std::vector<std::vector<double>> buffers_;  ///< one raw grid per chunk
  std::vector<double> ncontacts_;
  int partial_sums_ = 4;
};

}  // namespace lbdem::cg
