#!/usr/bin/env python3
"""Reference forces of LAMMPS pair gran/hooke/history and gran/hertz/history (with fix wall/gran
for a plane wall), computed from LAMMPS's documented equations (doc/src/pair_gran.rst) in the
order of operations of src/GRANULAR/pair_gran_{hooke,hertz}_history.cpp and fix_wall_gran.cpp,
independently of lbdem, and written in the style of LAMMPS's unittest/force-styles YAML files:

  init_forces / init_torques   at the initial state (setup: the shear history is not advanced)
  run_* after run_steps steps of velocity Verlet (fix nve/sphere: v += dt/2 f/m,
        omega += dt/2 t/(2/5 m r^2), x += dt v, forces, the same half kicks)

  F  = s [(k_n delta - m* gamma_n v_n) n - (k_t xi + m* gamma_t v_t)],  s = 1 (hooke) or
       sqrt(R* delta) (hertz);  |F_t| <= xmu |F_n|;  xi += v_t dt, then xi -= (xi.n) n;
  v_t with the full radii as lever arms; torque -R_i n x F_t on i, -R_j n x F_t on j.

Usage: scripts/dem/lammps_gran_reference.py > tests/data/lammps_gran_reference.yaml
"""
import math
import sys


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


class Style:
    """pair_style gran/<kind>/history Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]"""

    def __init__(self, kind, kn, kt, gamma_n, gamma_t, xmu, dampflag, limit_damping=False):
        self.kind, self.kn, self.gamman, self.xmu = kind, kn, gamma_n, xmu
        self.kt = kn * 2.0 / 7.0 if kt is None else kt
        self.gammat = 0.5 * gamma_n if gamma_t is None else gamma_t
        if dampflag == 0:
            self.gammat = 0.0
        self.limit_damping = limit_damping
        self.line = "gran/%s/history %r %s %r %s %r %d%s" % (
            kind, kn, "NULL" if kt is None else repr(kt), gamma_n,
            "NULL" if gamma_t is None else repr(gamma_t), xmu, dampflag,
            " limit_damping" if limit_damping else "")

    def contact(self, delx, dely, delz, vr, radi, radj, wi, wj, meff, shear, shearupdate, dt):
        """One contact, del = x_i - x_j (or x_i - wall contact point, radj = 0 and wj = 0):
        returns the force on i, (n x F_t) for the torques, and updates shear in place."""
        rsq = delx * delx + dely * dely + delz * delz
        r = math.sqrt(rsq)
        rinv = 1.0 / r
        rsqinv = 1.0 / rsq
        radsum = radi + radj
        vr1, vr2, vr3 = vr
        vnnr = vr1 * delx + vr2 * dely + vr3 * delz
        vn1, vn2, vn3 = delx * vnnr * rsqinv, dely * vnnr * rsqinv, delz * vnnr * rsqinv
        vt1, vt2, vt3 = vr1 - vn1, vr2 - vn2, vr3 - vn3
        wr1 = (radi * wi[0] + radj * wj[0]) * rinv
        wr2 = (radi * wi[1] + radj * wj[1]) * rinv
        wr3 = (radi * wi[2] + radj * wj[2]) * rinv
        damp = meff * self.gamman * vnnr * rsqinv
        ccel = self.kn * (radsum - r) * rinv - damp
        polyhertz = 1.0
        if self.kind == "hertz":
            reff = radi if radj == 0 else radi * radj / radsum
            polyhertz = math.sqrt((radsum - r) * reff)
            ccel *= polyhertz
        if self.limit_damping and ccel < 0.0:
            ccel = 0.0
        vtr1 = vt1 - (delz * wr2 - dely * wr3)
        vtr2 = vt2 - (delx * wr3 - delz * wr1)
        vtr3 = vt3 - (dely * wr1 - delx * wr2)
        if shearupdate:
            shear[0] += vtr1 * dt
            shear[1] += vtr2 * dt
            shear[2] += vtr3 * dt
        shrmag = math.sqrt(shear[0] ** 2 + shear[1] ** 2 + shear[2] ** 2)
        rsht = (shear[0] * delx + shear[1] * dely + shear[2] * delz) * rsqinv
        if shearupdate:
            shear[0] -= rsht * delx
            shear[1] -= rsht * dely
            shear[2] -= rsht * delz
        kt, mg = self.kt, meff * self.gammat
        fs1 = -polyhertz * (kt * shear[0] + mg * vtr1)
        fs2 = -polyhertz * (kt * shear[1] + mg * vtr2)
        fs3 = -polyhertz * (kt * shear[2] + mg * vtr3)
        fs = math.sqrt(fs1 * fs1 + fs2 * fs2 + fs3 * fs3)
        fn = self.xmu * abs(ccel * r)
        if fs > fn:
            if shrmag != 0.0:
                shear[0] = (fn / fs) * (shear[0] + mg * vtr1 / kt) - mg * vtr1 / kt
                shear[1] = (fn / fs) * (shear[1] + mg * vtr2 / kt) - mg * vtr2 / kt
                shear[2] = (fn / fs) * (shear[2] + mg * vtr3 / kt) - mg * vtr3 / kt
                fs1 *= fn / fs
                fs2 *= fn / fs
                fs3 *= fn / fs
            else:
                fs1 = fs2 = fs3 = 0.0
        f = [delx * ccel + fs1, dely * ccel + fs2, delz * ccel + fs3]
        tor = [rinv * (dely * fs3 - delz * fs2), rinv * (delz * fs1 - delx * fs3),
               rinv * (delx * fs2 - dely * fs1)]
        return f, tor, {"normal_force": ccel * r, "tangential_force": math.sqrt(fs1 * fs1 + fs2 * fs2 + fs3 * fs3),
                        "slip": fs > fn}


class Scene:
    """Spheres i = 0, 1, ... (pairs in order i < j) and optionally the plane z = 0 (wall/gran
    zplane 0.0 NULL) acting on every sphere; a frozen sphere (fix freeze) has meff = the other's
    mass and does not move."""

    def __init__(self, style, atoms, wall=False, frozen=(), dt=1e-4, steps=4):
        self.style, self.atoms, self.wall, self.frozen = style, atoms, wall, set(frozen)
        self.dt, self.steps = dt, steps
        n = len(atoms)
        self.shear = {(i, j): [0.0, 0.0, 0.0] for i in range(n) for j in range(i + 1, n)}
        self.wall_shear = {i: [0.0, 0.0, 0.0] for i in range(n)}
        self.info = []

    def forces(self, shearupdate):
        n = len(self.atoms)
        f = [[0.0, 0.0, 0.0] for _ in range(n)]
        t = [[0.0, 0.0, 0.0] for _ in range(n)]
        self.info = []
        for i in range(n):
            for j in range(i + 1, n):
                a, b = self.atoms[i], self.atoms[j]
                d = sub(a["x"], b["x"])
                if d[0] ** 2 + d[1] ** 2 + d[2] ** 2 >= (a["r"] + b["r"]) ** 2:
                    self.shear[(i, j)] = [0.0, 0.0, 0.0]
                    continue
                mi, mj = a["m"], b["m"]
                meff = mi * mj / (mi + mj)
                if i in self.frozen:
                    meff = mj
                if j in self.frozen:
                    meff = mi
                fx, tor, inf = self.style.contact(d[0], d[1], d[2], sub(a["v"], b["v"]), a["r"],
                                                  b["r"], a["w"], b["w"], meff, self.shear[(i, j)],
                                                  shearupdate, self.dt)
                self.info.append(inf)
                for k in range(3):
                    f[i][k] += fx[k]
                    f[j][k] -= fx[k]
                    t[i][k] -= a["r"] * tor[k]
                    t[j][k] -= b["r"] * tor[k]
            if self.wall:
                a = self.atoms[i]
                dz = a["x"][2]  # contact point (x, y, 0): del = (0, 0, z)
                if dz >= a["r"]:
                    self.wall_shear[i] = [0.0, 0.0, 0.0]
                    continue
                fx, tor, inf = self.style.contact(0.0, 0.0, dz, a["v"], a["r"], 0.0, a["w"],
                                                  [0.0, 0.0, 0.0], a["m"], self.wall_shear[i],
                                                  shearupdate, self.dt)
                self.info.append(inf)
                for k in range(3):
                    f[i][k] += fx[k]
                    t[i][k] -= a["r"] * tor[k]
        return f, t

    def run(self):
        f, t = self.forces(False)
        init = ([list(x) for x in f], [list(x) for x in t], self.info)
        h = 0.5 * self.dt
        for _ in range(self.steps):
            for i, a in enumerate(self.atoms):
                if i in self.frozen:
                    continue
                inertia = 0.4 * a["m"] * a["r"] ** 2
                for k in range(3):
                    a["v"][k] += h * f[i][k] / a["m"]
                    a["w"][k] += h * t[i][k] / inertia
                    a["x"][k] += self.dt * a["v"][k]
            f, t = self.forces(True)
            for i, a in enumerate(self.atoms):
                if i in self.frozen:
                    continue
                inertia = 0.4 * a["m"] * a["r"] ** 2
                for k in range(3):
                    a["v"][k] += h * f[i][k] / a["m"]
                    a["w"][k] += h * t[i][k] / inertia
        return init, (f, t, self.info)


def atom(r, m, x, v, w):
    return {"r": r, "m": m, "x": list(x), "v": list(v), "w": list(w)}


def vec(v):
    return "[" + ", ".join(repr(float(c)) for c in v) + "]"


def case(name, about, scene):
    start = [dict(a, x=list(a["x"]), v=list(a["v"]), w=list(a["w"])) for a in scene.atoms]
    (f0, t0, inf0), (f1, t1, inf1) = scene.run()
    out = ["  - name: " + name, "    about: " + about,
           "    pair_style: " + scene.style.line,
           "    wall: " + ("zplane 0.0 NULL" if scene.wall else "none"),
           "    frozen: " + vec(sorted(scene.frozen)),
           "    dt: " + repr(scene.dt), "    run_steps: %d" % scene.steps, "    atoms:"]
    for a in start:
        out.append("      - {radius: %r, mass: %r, x: %s, v: %s, omega: %s}" %
                   (a["r"], a["m"], vec(a["x"]), vec(a["v"]), vec(a["w"])))
    out.append("    init_contacts: [" + ", ".join(
        "{normal_force: %r, tangential_force: %r, slip: %s}" % (c["normal_force"], c["tangential_force"],
                                                              str(c["slip"]).lower()) for c in inf0) + "]")
    out.append("    init_forces: [" + ", ".join(vec(x) for x in f0) + "]")
    out.append("    init_torques: [" + ", ".join(vec(x) for x in t0) + "]")
    out.append("    run_contacts: [" + ", ".join(
        "{normal_force: %r, tangential_force: %r, slip: %s}" % (c["normal_force"], c["tangential_force"],
                                                              str(c["slip"]).lower()) for c in inf1) + "]")
    out.append("    run_x: [" + ", ".join(vec(a["x"]) for a in scene.atoms) + "]")
    out.append("    run_v: [" + ", ".join(vec(a["v"]) for a in scene.atoms) + "]")
    out.append("    run_omega: [" + ", ".join(vec(a["w"]) for a in scene.atoms) + "]")
    out.append("    run_forces: [" + ", ".join(vec(x) for x in f1) + "]")
    out.append("    run_torques: [" + ", ".join(vec(x) for x in t1) + "]")
    return out


def main():
    m = 4.0 / 3.0 * math.pi * 0.5 ** 3 * 2.5  # radius 0.5, density 2.5 (LJ-like units)
    hooke = Style("hooke", 2.0e5, None, 50.0, None, 0.5, 1)
    hooke_kt = Style("hooke", 2.0e5, 7.0e4, 50.0, 30.0, 0.4, 0)
    hooke_ld = Style("hooke", 2.0e5, None, 50.0, None, 0.5, 1, limit_damping=True)
    hertz = Style("hertz", 2.0e5, None, 50.0, None, 0.5, 1)
    hertz_ld = Style("hertz", 2.0e5, None, 50.0, None, 0.5, 1, limit_damping=True)
    cases = []
    cases += case("hooke_stick", "approach with sliding and spins; the spring holds (no slip)",
                  Scene(hooke, [atom(0.5, m, (0, 0, 0), (0.05, 0.02, -0.3), (0.4, -0.2, 0.3)),
                                atom(0.5, m, (0.1, -0.05, -0.99), (0, 0.01, 0.1), (0, 0.5, -0.1))],
                        dt=2e-5, steps=6))
    cases += case("hooke_slip", "fast sliding: Coulomb cap |F_t| = xmu |F_n| and the history reset",
                  Scene(hooke, [atom(0.5, m, (0, 0, 0), (3.0, -1.0, -0.2), (0, 0, 0)),
                                atom(0.5, m, (0.0, 0.05, -0.998), (-2.0, 0.5, 0.0), (1.0, 2.0, 0))],
                        dt=2e-5, steps=6))
    cases += case("hooke_tensile", "fast separation: the dashpot pulls (F_n < 0) and the cap uses |F_n|",
                  Scene(hooke, [atom(0.5, m, (0, 0, 0), (0.4, 0, 2.0), (0, 0, 0)),
                                atom(0.5, m, (0.02, 0.01, -0.9995), (0, 0, -2.0), (0, 0, 0))],
                        dt=1e-5, steps=3))
    cases += case("hooke_tensile_limit_damping", "the same with limit_damping: F_n clamped at 0",
                  Scene(hooke_ld, [atom(0.5, m, (0, 0, 0), (0.4, 0, 2.0), (0, 0, 0)),
                                   atom(0.5, m, (0.02, 0.01, -0.9995), (0, 0, -2.0), (0, 0, 0))],
                        dt=1e-5, steps=3))
    cases += case("hooke_kt_dampflag0", "explicit Kt and gamma_t, dampflag 0 (no tangential dashpot), unequal spheres",
                  Scene(hooke_kt, [atom(0.5, m, (0, 0, 0), (0.5, 0.3, -0.4), (2, 0, -1)),
                                   atom(0.3, 0.6 * m, (0.2, 0, -0.77), (-0.2, 0, 0.1), (0, -3, 0))],
                        dt=2e-5, steps=6))
    cases += case("hooke_wall", "fix wall/gran zplane: sliding, spinning sphere on the floor",
                  Scene(hooke, [atom(0.5, m, (0, 0, 0.499), (1.0, 0.2, -0.5), (0.5, 1.5, 3.0))],
                        wall=True, dt=2e-5, steps=6))
    cases += case("hooke_frozen", "fix freeze on sphere 1: m* = the moving sphere's mass",
                  Scene(hooke, [atom(0.5, m, (0, 0, 0), (0.3, 0.0, -0.5), (0, 1, 0)),
                                atom(0.5, m, (0.05, 0.0, -0.995), (0, 0, 0), (0, 0, 0))],
                        frozen=(1,), dt=2e-5, steps=6))
    cases += case("hertz_stick", "Hertz: approach with sliding and spins, unequal spheres",
                  Scene(hertz, [atom(0.5, m, (0, 0, 0), (0.05, 0.02, -0.3), (0.4, -0.2, 0.3)),
                                atom(0.4, 0.7 * m, (0.1, -0.05, -0.89), (0, 0.01, 0.1), (0, 0.5, -0.1))],
                        dt=2e-5, steps=6))
    cases += case("hertz_slip", "Hertz: fast sliding, the cap and the history reset",
                  Scene(hertz, [atom(0.5, m, (0, 0, 0), (3.0, -1.0, -0.2), (0, 0, 0)),
                                atom(0.5, m, (0.0, 0.05, -0.997), (-2.0, 0.5, 0.0), (1.0, 2.0, 0))],
                        dt=2e-5, steps=40))
    cases += case("hertz_tensile_limit_damping", "Hertz: fast separation with limit_damping",
                  Scene(hertz_ld, [atom(0.5, m, (0, 0, 0), (0.4, 0, 2.0), (0, 0, 0)),
                                   atom(0.5, m, (0.02, 0.01, -0.9995), (0, 0, -2.0), (0, 0, 0))],
                        dt=1e-5, steps=3))
    cases += case("hertz_wall", "Hertz, fix wall/gran zplane: R* = R, m* = m",
                  Scene(hertz, [atom(0.5, m, (0, 0, 0.498), (1.0, 0.2, -0.5), (0.5, 1.5, 3.0))],
                        wall=True, dt=2e-5, steps=6))
    print("---")
    print("# Reference forces and trajectories of LAMMPS pair gran/hooke/history and")
    print("# gran/hertz/history (+ fix wall/gran zplane), computed from the documented equations")
    print("# (LAMMPS doc/src/pair_gran.rst; order of operations of src/GRANULAR/pair_gran_*_history.cpp)")
    print("# by scripts/dem/lammps_gran_reference.py, in the style of LAMMPS unittest/force-styles.")
    print("# Units are LAMMPS's (any consistent set); forces on each atom, i < j.")
    print("epsilon: 1e-12")
    print("cases:")
    print("\n".join(cases))
    print("...")


if __name__ == "__main__":
    main()
