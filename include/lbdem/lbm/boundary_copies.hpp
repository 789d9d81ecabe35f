#pragma once
// The fluid's boundary links (boundary.hpp) compiled for each step parity of its streaming
// pattern: copy links as runs of flat slot indices (a face's links along a row or a column, one
// loop each instead of one entry per population), open links as entries that extrapolate the
// non-equilibrium part from their inner cell. Fluid compiles them once and applies them after
// every sweep to fill the next step's incoming populations.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/boundary.hpp"
#include "lbdem/lbm/equilibrium.hpp"

namespace lbdem::lbm {

template <lattice::Lattice L, Real T, class Streaming>
class BoundaryCopies {
  static constexpr int Q = L::Q;
  static constexpr int D = L::D;

 public:
  /// Compiles the links that feed the step of parity p: grid stride S, neighbour offsets nb.
  void compile(const BoundaryLinks& links, int p, index_t S, const index_t* nb) {
    // Links feed step p: they write the slots step p reads, from the slots step 1-p wrote.
    index_t rd[Q], wr[Q], rd_prev[Q], wr_prev[Q];
    Streaming::template offsets<L>(p, S, nb, rd, wr);
    Streaming::template offsets<L>(1 - p, S, nb, rd_prev, wr_prev);
    auto& copies = copies_[static_cast<std::size_t>(p)];
    auto& opens = opens_[static_cast<std::size_t>(p)];
    std::vector<CopyEntry> entries;
    entries.reserve(links.copies.size());
    for (const CopyLink& l : links.copies)
      entries.push_back({rd[l.i] + l.x, wr_prev[l.j] + l.y, T(l.add)});
    // Runs of entries whose destination and source advance by the same stride, with the same
    // wall term. Every copy writes a slot no other copy reads (they read post-collision slots
    // and write the ones the next step reads), so the order is free.
    std::sort(entries.begin(), entries.end(),
              [](const CopyEntry& a, const CopyEntry& b) { return a.dst < b.dst; });
    for (std::size_t k = 0; k < entries.size();) {
      CopyRun run{entries[k].dst, entries[k].src, 1, 1, entries[k].add};
      std::size_t m = k + 1;
      if (m < entries.size()) run.stride = entries[m].dst - run.dst;
      while (m < entries.size() && entries[m].add == run.add &&
             entries[m].dst - entries[m - 1].dst == run.stride &&
             entries[m].src - entries[m - 1].src == run.stride)
        ++m, ++run.len;
      copies.push_back(run);
      k = m;
    }
    copy_count_[static_cast<std::size_t>(p)] = static_cast<index_t>(entries.size());
    for (const OpenLink& l : links.opens) {
      OpenEntry e{rd[l.i] + l.x, l.xf, l.i, l.pressure, T(l.rho), {}};
      for (int a = 0; a < D; ++a) e.u[a] = T(l.u[static_cast<std::size_t>(a)]);
      opens.push_back(e);
    }
    for (int i = 0; i < Q; ++i)
      written_prev_[static_cast<std::size_t>(p)][static_cast<std::size_t>(i)] = wr_prev[i];
  }

  /// Fills the incoming boundary populations of f for the step of parity p.
  void apply(T* const f, int p) const {
    const auto& copies = copies_[static_cast<std::size_t>(p)];
    const auto& opens = opens_[static_cast<std::size_t>(p)];
    const auto& wp = written_prev_[static_cast<std::size_t>(p)];
    parallel_for_work(static_cast<index_t>(copies.size()), copy_count_[static_cast<std::size_t>(p)],
                      [&](index_t k) {
                        const CopyRun& e = copies[static_cast<std::size_t>(k)];
                        T* const d = f + e.dst;
                        const T* const s = f + e.src;
                        if (e.stride == 1) {
#pragma omp simd
                          for (index_t m = 0; m < e.len; ++m) d[m] = s[m] + e.add;
                        } else {
                          for (index_t m = 0; m < e.len; ++m)
                            d[m * e.stride] = s[m * e.stride] + e.add;
                        }
                      });
    if (opens.empty()) return;
    // Open links read only post-collision slots of fluid cells and write only slots that fluid
    // cells read from outside, so the two sets never overlap and the order does not matter.
    parallel_for_work(static_cast<index_t>(opens.size()), 8 * static_cast<index_t>(opens.size()),
                      [&](index_t k) {
                        const OpenEntry& e = opens[static_cast<std::size_t>(k)];
                        T post[Q];
                        T rho = 0;
                        T j[D] = {};
                        for (int i = 0; i < Q; ++i) {
                          post[i] = f[wp[static_cast<std::size_t>(i)] + e.xf];
                          rho += post[i];
                          for (int a = 0; a < D; ++a) j[a] += T(L::c[i][a]) * post[i];
                        }
                        T uf[D];
                        for (int a = 0; a < D; ++a) uf[a] = j[a] / rho;
                        const T usq_f = squared_speed<L, T>(uf);
                        const T rho_g = e.pressure ? e.rho : rho;
                        T ug[D];
                        for (int a = 0; a < D; ++a) ug[a] = e.pressure ? uf[a] : e.u[a];
                        const T usq_g = squared_speed<L, T>(ug);
                        f[e.dst] = equilibrium<L, T>(e.i, rho_g, ug, usq_g) + post[e.i] -
                                   equilibrium<L, T>(e.i, rho, uf, usq_f);
                      });
  }

 private:
  struct CopyEntry {
    index_t dst;
    index_t src;
    T add;
  };
  /// Copy entries dst + k s <- src + k s (+ add), k < len: a face's links along a row (s = 1)
  /// or a column (s = the row pitch), one loop instead of one 24-byte entry per population.
  struct CopyRun {
    index_t dst;
    index_t src;
    index_t stride;
    index_t len;
    T add;
  };
  struct OpenEntry {
    index_t dst;
    index_t xf;
    int i;
    bool pressure;
    T rho;
    T u[D];
  };

  std::array<std::vector<CopyRun>, 2> copies_;
  std::array<index_t, 2> copy_count_{};  ///< copied populations per parity
  std::array<std::vector<OpenEntry>, 2> opens_;
  std::array<std::array<index_t, Q>, 2> written_prev_{};
};

}  // namespace lbdem::lbm
