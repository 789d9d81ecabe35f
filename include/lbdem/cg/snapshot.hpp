#pragma once
// The CSV snapshot format of lbdem-cg (docs/guide-cg.md) and its reader.
//   particles file: header row naming columns, any order, '#' lines are comments:
//     x, y[, z], vx, vy[, vz], r, and m (mass) or rho (grain density: m = ρ V); optional id.
//   contacts file: i, j, fx, fy[, fz] and the contact point cx, cy[, cz], or the branch vectors
//     bix.. biz, bjx.. bjz (from the contact point to the centres of i and j), or both; each set
//     complete or absent. i and j are particle ids if the particles file has an id column, else
//     0-based rows; j = -1: wall. f is the force on particle i.
//   series index: t, particles[, contacts] with file paths relative to the index file.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "lbdem/cg/view.hpp"
#include "lbdem/core/error.hpp"

namespace lbdem::cg {

namespace detail {
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<index_t> line;  ///< file line of each row (for messages)
  std::string path;

  [[nodiscard]] index_t find(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<index_t>(k);
    return -1;
  }
  [[nodiscard]] index_t need(const std::string& name) const {
    const index_t k = find(name);
    require(k >= 0, "cg: ", path, ": missing column '", name, "'");
    return k;
  }
  [[nodiscard]] double number(std::size_t row, index_t col) const {
    const std::string& s = rows[row][static_cast<std::size_t>(col)];
    std::size_t used = 0;
    double v = 0;
    bool ok = !s.empty();
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      ok = false;
    }
    while (ok && used < s.size() && (s[used] == ' ' || s[used] == '\r')) ++used;
    require(ok && used == s.size(), "cg: ", path, " line ", line[row], ", column '",
            header[static_cast<std::size_t>(col)], "': '", s, "' is not a number");
    return v;
  }
};

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// A particle id read as a number: an integer of at most 2^53 in magnitude (a cast is UB beyond).
inline long long as_id(double v, const std::string& path, index_t line) {
  require(v == std::floor(v) && std::abs(v) <= 9007199254740992.0, "cg: ", path, " line ", line,
          ": id ", v, " is not an integer of at most 2^53");
  return static_cast<long long>(v);
}

inline CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), "cg: cannot open '", path, "'");
  CsvTable t;
  t.path = path;
  std::string line;
  index_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') f.emplace_back();
    if (t.header.empty()) {
      t.header = f;
      continue;
    }
    require(f.size() == t.header.size(), "cg: ", path, " line ", no, " has ", f.size(),
            " fields, the header has ", t.header.size());
    t.rows.push_back(std::move(f));
    t.line.push_back(no);
  }
  require(!t.header.empty(), "cg: '", path, "' has no header row");
  return t;
}
}  // namespace detail

/// One snapshot held as structure-of-arrays, with views for CoarseGrain.
template <int D>
struct Snapshot {
  double t = 0;
  std::array<std::vector<double>, D> x, v, cp, f, bi, bj;
  std::vector<double> r, m;
  std::vector<index_t> ci, cj;
  bool has_points = true;  ///< contact points cp given (else derived from x_i and bi)
  bool has_branches = false;

  [[nodiscard]] index_t particles() const { return static_cast<index_t>(r.size()); }
  [[nodiscard]] index_t contacts() const { return static_cast<index_t>(ci.size()); }

  [[nodiscard]] ParticleView<double, D> particle_view() const {
    ParticleView<double, D> p;
    p.n = particles();
    for (int a = 0; a < D; ++a) p.x.c[a] = {x[a].data(), 1}, p.v.c[a] = {v[a].data(), 1};
    p.radius = {r.data(), 1};
    p.mass = {m.data(), 1};
    return p;
  }
  [[nodiscard]] ContactView<double, D> contact_view() const {
    ContactView<double, D> c;
    c.n = contacts();
    c.i = {ci.data(), 1};
    c.j = {cj.data(), 1};
    for (int a = 0; a < D; ++a) {
      if (has_points) c.point.c[a] = {cp[a].data(), 1};
      c.force.c[a] = {f[a].data(), 1};
      if (has_branches) c.branch_i.c[a] = {bi[a].data(), 1}, c.branch_j.c[a] = {bj[a].data(), 1};
    }
    return c;
  }
};

/// Reads a particles file and (if contacts_path is not empty) a contacts file.
template <int D>
Snapshot<D> read_snapshot(const std::string& particles_path, const std::string& contacts_path) {
  static_assert(D == 2 || D == 3, "lbdem::cg::read_snapshot: D must be 2 or 3");
  const char* ax = "xyz";
  Snapshot<D> s;
  const auto p = detail::read_csv(particles_path);
  require(D == 3 || p.find("z") < 0, "cg: ", particles_path,
          " has a 'z' column but the snapshot was read as 2D (use --dim 3)");
  require(D == 2 || p.find("z") >= 0, "cg: ", particles_path,
          ": missing column 'z' (a 3D snapshot; use --dim 2 for disks)");
  std::array<index_t, D> cx{}, cv{};
  for (int a = 0; a < D; ++a) {
    cx[a] = p.need(std::string(1, ax[a]));
    cv[a] = p.need(std::string("v") + ax[a]);
  }
  const index_t cr = p.need("r"), cm = p.find("m"), crho = p.find("rho"), cid = p.find("id");
  require(cm >= 0 || crho >= 0, "cg: ", particles_path, ": need a mass column 'm' or a grain ",
          "density column 'rho'");
  std::unordered_map<long long, index_t> row_of;
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    for (int a = 0; a < D; ++a) {
      s.x[a].push_back(p.number(k, cx[a]));
      s.v[a].push_back(p.number(k, cv[a]));
    }
    const double r = p.number(k, cr);
    require(r > 0, "cg: ", particles_path, " line ", p.line[k], ": radius ", r, " must be > 0");
    s.r.push_back(r);
    const double vol = D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
    s.m.push_back(cm >= 0 ? p.number(k, cm) : p.number(k, crho) * vol);
    require(s.m.back() > 0, "cg: ", particles_path, " line ", p.line[k], ": mass ", s.m.back(),
            " must be > 0");
    if (cid >= 0) {
      const auto id = detail::as_id(p.number(k, cid), particles_path, p.line[k]);
      require(row_of.emplace(id, static_cast<index_t>(k)).second, "cg: ", particles_path, " line ",
              p.line[k], ": duplicate id ", id);
    }
  }
  if (contacts_path.empty()) return s;
  const auto c = detail::read_csv(contacts_path);
  const index_t ci = c.need("i"), cj = c.need("j");
  std::array<index_t, D> cc{}, cf{}, cbi{}, cbj{};
  // Each column set (contact point, branches to i and j) complete or absent.
  const auto column_set = [&](const std::string& prefix, std::array<index_t, D>& cols) {
    std::string have, missing;
    for (int a = 0; a < D; ++a) {
      const std::string name = prefix + ax[a];
      cols[a] = c.find(name);
      std::string& list = cols[a] >= 0 ? have : missing;
      list += (list.empty() ? "" : ", ") + name;
    }
    require(have.empty() || missing.empty(), "cg: ", contacts_path, ": has column(s) ", have,
            " but not ", missing, "; give all of ", prefix, "x..", prefix, ax[D - 1], " or none");
    return !have.empty();
  };
  for (int a = 0; a < D; ++a) cf[a] = c.need(std::string("f") + ax[a]);
  s.has_points = column_set("c", cc);
  const bool has_bi = column_set("bi", cbi), has_bj = column_set("bj", cbj);
  require(has_bi == has_bj, "cg: ", contacts_path, ": has branch vectors ", has_bi ? "bi" : "bj",
          "x.. but not ", has_bi ? "bj" : "bi",
          "x..; give both branch vectors (to i and to j) or neither");
  s.has_branches = has_bi;
  require(s.has_points || s.has_branches, "cg: ", contacts_path,
          ": needs the contact point (cx, cy", D == 3 ? ", cz" : "",
          ") or the branch vectors (bix.., bjx..), or both");
  const auto row = [&](double id, std::size_t k, const char* which) -> index_t {
    if (id < 0) return -1;
    if (cid < 0) {
      require(id < static_cast<double>(s.particles()), "cg: ", contacts_path, " line ", c.line[k],
              ": ", which, " = ", id, " but there are ", s.particles(), " particles (rows 0 .. ",
              s.particles() - 1, ")");
      return static_cast<index_t>(id);
    }
    const auto it = row_of.find(detail::as_id(id, contacts_path, c.line[k]));
    require(it != row_of.end(), "cg: ", contacts_path, " line ", c.line[k], ": ", which, " = ", id,
            " is not a particle id");
    return it->second;
  };
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    const index_t i = row(c.number(k, ci), k, "i");
    require(i >= 0, "cg: ", contacts_path, " line ", c.line[k], ": i must name a particle, got ",
            c.number(k, ci));
    s.ci.push_back(i);
    s.cj.push_back(row(c.number(k, cj), k, "j"));
    for (int a = 0; a < D; ++a) {
      if (s.has_points) s.cp[a].push_back(c.number(k, cc[a]));
      s.f[a].push_back(c.number(k, cf[a]));
      if (s.has_branches) {
        s.bi[a].push_back(c.number(k, cbi[a]));
        s.bj[a].push_back(c.number(k, cbj[a]));
      }
    }
  }
  return s;
}

struct SeriesEntry {
  double t = 0;
  std::string particles, contacts;
};

/// Reads a series index (t, particles[, contacts]); paths relative to the index's folder.
inline std::vector<SeriesEntry> read_series(const std::string& index_path) {
  const auto c = detail::read_csv(index_path);
  const index_t ct = c.need("t"), cp = c.need("particles"), cc = c.find("contacts");
  const auto dir = std::filesystem::path(index_path).parent_path();
  std::vector<SeriesEntry> out;
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    SeriesEntry e;
    e.t = c.number(k, ct);
    e.particles = (dir / c.rows[k][static_cast<std::size_t>(cp)]).string();
    if (cc >= 0 && !c.rows[k][static_cast<std::size_t>(cc)].empty())
      e.contacts = (dir / c.rows[k][static_cast<std::size_t>(cc)]).string();
    require(out.empty() || e.t > out.back().t, "cg: ", index_path, " line ", c.line[k], ": time ",
            e.t, " does not increase");
    out.push_back(std::move(e));
  }
  require(!out.empty(), "cg: ", index_path, " lists no snapshots");
  return out;
}

/// Writes a snapshot in the same format (for tests, examples and other codes' converters).
template <int D>
void write_snapshot(const Snapshot<D>& s, const std::string& particles_path,
                    const std::string& contacts_path) {
  const char* ax = "xyz";
  std::ofstream p(particles_path);
  require(p.good(), "cg: cannot write '", particles_path, "'");
  p.precision(17);
  for (int a = 0; a < D; ++a) p << ax[a] << ',';
  for (int a = 0; a < D; ++a) p << 'v' << ax[a] << ',';
  p << "r,m\n";
  for (index_t k = 0; k < s.particles(); ++k) {
    for (int a = 0; a < D; ++a) p << s.x[a][k] << ',';
    for (int a = 0; a < D; ++a) p << s.v[a][k] << ',';
    p << s.r[k] << ',' << s.m[k] << '\n';
  }
  if (contacts_path.empty()) return;
  std::ofstream c(contacts_path);
  require(c.good(), "cg: cannot write '", contacts_path, "'");
  c.precision(17);
  require(s.has_points || s.has_branches, "cg: write_snapshot ", contacts_path,
          ": the snapshot has neither contact points nor branch vectors");
  c << "i,j";
  if (s.has_points)
    for (int a = 0; a < D; ++a) c << ",c" << ax[a];
  for (int a = 0; a < D; ++a) c << ",f" << ax[a];
  if (s.has_branches) {
    for (int a = 0; a < D; ++a) c << ",bi" << ax[a];
    for (int a = 0; a < D; ++a) c << ",bj" << ax[a];
  }
  c << '\n';
  for (index_t k = 0; k < s.contacts(); ++k) {
    c << s.ci[k] << ',' << s.cj[k];
    if (s.has_points)
      for (int a = 0; a < D; ++a) c << ',' << s.cp[a][k];
    for (int a = 0; a < D; ++a) c << ',' << s.f[a][k];
    if (s.has_branches) {
      for (int a = 0; a < D; ++a) c << ',' << s.bi[a][k];
      for (int a = 0; a < D; ++a) c << ',' << s.bj[a][k];
    }
    c << '\n';
  }
}

/// Writes a series of snapshots and its index, the input of `lbdem-cg --series`: the files
/// particles_NNNN.csv and contacts_NNNN.csv and series.csv (t, particles, contacts) in `dir`,
/// the index rewritten after every snapshot so that it is valid while a run goes on.
class SnapshotSeries {
 public:
  explicit SnapshotSeries(std::filesystem::path dir) : dir_(std::move(dir)) {
    std::filesystem::create_directories(dir_);
  }
  template <int D>
  void write(const Snapshot<D>& s) {
    require(index_.empty() || s.t > last_t_, "cg: SnapshotSeries: time ", s.t,
            " does not increase (last ", last_t_, ")");
    char pn[40], cn[40];
    std::snprintf(pn, sizeof pn, "particles_%04zu.csv", count_);
    std::snprintf(cn, sizeof cn, "contacts_%04zu.csv", count_);
    write_snapshot(s, (dir_ / pn).string(), (dir_ / cn).string());
    add(s.t, pn, cn);
  }
  /// Continues a series an earlier run wrote (a restart): snapshots 0 .. times.size() − 1 are on
  /// disk at those times; the index lists them again and the next write() numbers on.
  void resume(const std::vector<double>& times) {
    require(count_ == 0, "cg: SnapshotSeries: resume() after write()");
    for (const double t : times) {
      char pn[40], cn[40];
      std::snprintf(pn, sizeof pn, "particles_%04zu.csv", count_);
      std::snprintf(cn, sizeof cn, "contacts_%04zu.csv", count_);
      add(t, pn, cn);
    }
  }
  [[nodiscard]] std::size_t size() const { return count_; }

 private:
  void add(double t, const char* pn, const char* cn) {
    std::ostringstream row;
    row.precision(17);
    row << t << ',' << pn << ',' << cn << '\n';
    index_ += row.str();
    std::ofstream f(dir_ / "series.csv");
    require(f.good(), "cg: cannot write '", (dir_ / "series.csv").string(), "'");
    f << "t,particles,contacts\n" << index_;
    ++count_, last_t_ = t;
  }

  std::filesystem::path dir_;
  std::string index_;
  std::size_t count_ = 0;
  double last_t_ = 0;
};

}  // namespace lbdem::cg
