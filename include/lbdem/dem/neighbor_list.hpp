#pragma once
// Verlet neighbour list with a skin, built from linked cells in O(N).
//
// The list is a half list in compressed rows: row i holds the partners j > i with
// |x_i − x_j| < R_i + R_j + skin, sorted by j. Because rows are sorted, the contact history of a
// pair is carried from the old list to the new one by a merge of the two rows (O(N), no hash
// map). A transposed index (for each j, the pairs where it is the second body) lets the force
// gather run per particle without write races. Buffers grow geometrically and are reused, so in
// a steady state a rebuild allocates nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/io/state_io.hpp"

namespace lbdem::dem {

template <Real T, int D>
class NeighborList {
 public:
  /// Pairs of row i are [start[i], start[i+1]); partner of pair k is partner[k].
  SoaArray<index_t> start, partner;
  /// Transposed index: pairs where particle j is the partner are tpair[tstart[j] .. tstart[j+1]).
  SoaArray<index_t> tstart, tpair;

  [[nodiscard]] index_t pair_count() const { return static_cast<index_t>(partner.size()); }
  [[nodiscard]] index_t builds() const { return builds_; }

  /// The list verbatim (rows, partners, transposed index, build count): a restart continues with
  /// the same pairs in the same order, so the per-pair state saved beside it stays aligned.
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view s) { return io::record_name(prefix, s); };
    io::write_raw(w, n("start"), start), io::write_raw(w, n("partner"), partner);
    io::write_raw(w, n("tstart"), tstart), io::write_raw(w, n("tpair"), tpair);
    w.write(n("builds"), static_cast<std::int64_t>(builds_));
  }
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view s) { return io::record_name(prefix, s); };
    io::read_raw(r, n("start"), start), io::read_raw(r, n("partner"), partner);
    io::read_raw(r, n("tstart"), tstart), io::read_raw(r, n("tpair"), tpair);
    std::int64_t b = 0;
    r.read(n("builds"), b);
    builds_ = static_cast<index_t>(b);
  }

  /// Rebuilds the list. Once the new pair count is known, `resize(count)` is called; then
  /// `carry(old_k, new_k)` for each pair present in both lists (to move its contact history).
  template <class Resize, class Carry>
  void build(const Particles<T, D>& p, const Domain<T, D>& dom, T skin, Resize&& resize,
             Carry&& carry) {
    const index_t n = p.size();
    T rmax = 0;
    for (index_t i = 0; i < n; ++i) rmax = std::max(rmax, p.radius[std::size_t(i)]);
    setup_grid(p, dom, 2 * rmax + skin);
    bin(p, dom);

    auto& nstart = next_start_;
    auto& npartner = next_partner_;
    nstart.assign(std::size_t(n + 1), 0);
    // Pass 1: count partners per row; pass 2: fill and sort. Both per particle, in parallel.
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (index_t i = 0; i < n; ++i) {
      index_t c = 0;
      for_each_candidate(p, dom, skin, i, [&](index_t) { ++c; });
      nstart[std::size_t(i + 1)] = c;
    }
    for (index_t i = 0; i < n; ++i) nstart[std::size_t(i + 1)] += nstart[std::size_t(i)];
    npartner.resize(std::size_t(nstart[std::size_t(n)]));
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (index_t i = 0; i < n; ++i) {
      index_t* row = npartner.data() + nstart[std::size_t(i)];
      index_t c = 0;
      for_each_candidate(p, dom, skin, i, [&](index_t j) { row[c++] = j; });
      std::sort(row, row + c);
    }
    resize(index_t(npartner.size()));
    // Carry history: merge the sorted old and new rows.
    if (!start.empty() && index_t(start.size()) == n + 1) {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
      for (index_t i = 0; i < n; ++i) {
        index_t a = start[std::size_t(i)], ae = start[std::size_t(i + 1)];
        index_t b = nstart[std::size_t(i)], be = nstart[std::size_t(i + 1)];
        while (a < ae && b < be) {
          const index_t ja = partner[std::size_t(a)], jb = npartner[std::size_t(b)];
          if (ja == jb)
            carry(a++, b++);
          else if (ja < jb)
            ++a;
          else
            ++b;
        }
      }
    }
    start.swap(nstart);
    partner.swap(npartner);
    transpose(n);
    ++builds_;
  }

 private:
  // The grid spans the domain on periodic axes and the particles' bounding box on bounded axes
  // (a big, sparsely filled domain costs nothing); cells grow if they would outnumber 4N.
  void setup_grid(const Particles<T, D>& p, const Domain<T, D>& dom, T cell_min) {
    const index_t n = p.size();
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      if (dom.periodic[sd] || n == 0) {
        lo_[sd] = dom.lo[d], len_[sd] = dom.length(d);
        continue;
      }
      const auto [mn, mx] = std::minmax_element(p.x[sd].begin(), p.x[sd].end());
      lo_[sd] = *mn, len_[sd] = std::max(*mx - *mn, cell_min);
    }
    T cell = cell_min;
    for (;;) {
      double total = 1;
      for (int d = 0; d < D; ++d)
        total *= std::max<double>(1, std::floor(len_[std::size_t(d)] / cell));
      if (total <= 4.0 * double(n) + 27) break;
      cell *= T(1.25);
    }
    ncell_total_ = 1;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      const T L = len_[sd];
      const index_t nc = std::max<index_t>(1, static_cast<index_t>(std::floor(L / cell)));
      if (dom.periodic[sd]) {
        // minimum image: a particle must never reach two images of another
        require(L >= 2 * cell_min, "periodic axis ", d, ": length ", L,
                " must be at least 2 x (2 R_max + skin) = ", 2 * cell_min);
      }
      ncell_[sd] = nc;
      inv_cell_[sd] = T(nc) / L;
      ncell_total_ *= nc;
    }
  }

  [[nodiscard]] index_t cell_coord(T x, int d, const Domain<T, D>& dom) const {
    auto c =
        static_cast<index_t>(std::floor((x - lo_[std::size_t(d)]) * inv_cell_[std::size_t(d)]));
    const index_t nc = ncell_[std::size_t(d)];
    if (dom.periodic[std::size_t(d)]) return ((c % nc) + nc) % nc;
    return std::clamp<index_t>(c, 0, nc - 1);
  }

  void bin(const Particles<T, D>& p, const Domain<T, D>& dom) {
    const index_t n = p.size();
    cell_of_.resize(std::size_t(n));
    cell_start_.assign(std::size_t(ncell_total_ + 1), 0);
    for (index_t i = 0; i < n; ++i) {
      index_t c = 0;
      for (int d = D - 1; d >= 0; --d)
        c = c * ncell_[std::size_t(d)] + cell_coord(p.x[std::size_t(d)][std::size_t(i)], d, dom);
      cell_of_[std::size_t(i)] = c;
      ++cell_start_[std::size_t(c + 1)];
    }
    for (index_t c = 0; c < ncell_total_; ++c)
      cell_start_[std::size_t(c + 1)] += cell_start_[std::size_t(c)];
    cell_items_.resize(std::size_t(n));
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (index_t i = 0; i < n; ++i)
      cell_items_[std::size_t(fill_[std::size_t(cell_of_[std::size_t(i)])]++)] = i;
  }

  /// Calls f(j) for every j > i within R_i + R_j + skin (minimum image on periodic axes).
  template <class F>
  void for_each_candidate(const Particles<T, D>& p, const Domain<T, D>& dom, T skin, index_t i,
                          F&& f) const {
    std::array<index_t, D> ci;
    index_t c = cell_of_[std::size_t(i)];
    for (int d = 0; d < D; ++d)
      ci[std::size_t(d)] = c % ncell_[std::size_t(d)], c /= ncell_[std::size_t(d)];
    std::array<T, D> xi;
    for (int d = 0; d < D; ++d) xi[std::size_t(d)] = p.x[std::size_t(d)][std::size_t(i)];
    const T ri = p.radius[std::size_t(i)];
    // Distinct neighbour cells per axis (a periodic axis of 1 or 2 cells must not visit a cell
    // twice through the wrap).
    std::array<std::array<index_t, 3>, D> cand;
    std::array<int, D> ncand;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      const index_t nc = ncell_[sd];
      int m = 0;
      for (index_t off = -1; off <= 1; ++off) {
        index_t q = ci[sd] + off;
        if (dom.periodic[sd])
          q = ((q % nc) + nc) % nc;
        else if (q < 0 || q >= nc)
          continue;
        bool dup = false;
        for (int u = 0; u < m; ++u) dup |= cand[sd][std::size_t(u)] == q;
        if (!dup) cand[sd][std::size_t(m++)] = q;
      }
      ncand[sd] = m;
    }
    int nstencil = 1;
    for (int d = 0; d < D; ++d) nstencil *= ncand[std::size_t(d)];
    for (int s = 0; s < nstencil; ++s) {
      std::array<index_t, D> cj;
      int code = s;
      for (int d = 0; d < D; ++d) {
        cj[std::size_t(d)] = cand[std::size_t(d)][std::size_t(code % ncand[std::size_t(d)])];
        code /= ncand[std::size_t(d)];
      }
      index_t cell = 0;
      for (int d = D - 1; d >= 0; --d) cell = cell * ncell_[std::size_t(d)] + cj[std::size_t(d)];
      for (index_t k = cell_start_[std::size_t(cell)]; k < cell_start_[std::size_t(cell + 1)];
           ++k) {
        const index_t j = cell_items_[std::size_t(k)];
        if (j <= i) continue;
        T r2 = 0;
        for (int d = 0; d < D; ++d) {
          const T dx = dom.image(xi[std::size_t(d)] - p.x[std::size_t(d)][std::size_t(j)], d);
          r2 += dx * dx;
        }
        const T cut = ri + p.radius[std::size_t(j)] + skin;
        if (r2 < cut * cut) f(j);
      }
    }
  }

  void transpose(index_t n) {
    tstart.assign(std::size_t(n + 1), 0);
    for (const index_t j : partner) ++tstart[std::size_t(j + 1)];
    for (index_t i = 0; i < n; ++i) tstart[std::size_t(i + 1)] += tstart[std::size_t(i)];
    tpair.resize(partner.size());
    fill_.assign(tstart.begin(), tstart.end() - 1);
    for (index_t k = 0; k < index_t(partner.size()); ++k)
      tpair[std::size_t(fill_[std::size_t(partner[std::size_t(k)])]++)] = k;
  }

  std::array<index_t, D> ncell_{};
  std::array<T, D> inv_cell_{}, lo_{}, len_{};
  index_t ncell_total_ = 1;
  std::vector<index_t> cell_of_, cell_start_, cell_items_, fill_;
  SoaArray<index_t> next_start_, next_partner_;
  index_t builds_ = 0;
};

}  // namespace lbdem::dem
