#!/usr/bin/env python3
"""Checks of an exported LAMMPS deck against the real LAMMPS (tests/peers/lammps_deck_test.sh).
Standard library only. Each subcommand prints what it measured and exits 1 on a fault.

  coefficients DIR EXPORT.json   every type pair's collision time and restitution from the written
                                 k_n and eta_n0, by LAMMPS's equation, over the masses bed.data gives
                                 its types: within the tolerance, and the worst the export printed
  collisions DIR LMP...          two-particle (and particle-wall) collisions in LAMMPS with the
                                 deck's contacts.lmp / walls.lmp at dt = tc/1000: measured e and
                                 contact time against the same equation and against ours
  run-log LOG ATOMS OMEGA        a run's thermo: the atom count throughout, theta = omega t
  same-frames A B                two dumps of the same steps (1 and 2 ranks): same atoms, same places
  wall-probe DIR LMP...          one particle resting on the turning smooth wall: its contact point
                                 moves with the wall, omega R
  rough-wall DIR WALLDUMP        the rough wall's particles at omega t: positions turned rigidly about
                                 +x from bed.data, velocity omega x r, spin omega
"""
import json
import math
import os
import subprocess
import sys

faults = []


def fault(text):
    faults.append(text)
    print("FAULT: " + text)


def read_data(path):
    """bed.data: per atom (type, diameter, density, x, y, z); the atom type count; the box half width."""
    atoms, types, half, section = {}, 0, 0.0, None
    for line in open(path):
        s = line.split("#")[0].split()
        if not s:
            continue
        if s[0] in ("Atoms", "Velocities"):
            section = s[0]
            continue
        if section is None:
            if len(s) == 3 and s[1:] == ["atom", "types"]:
                types = int(s[0])
            if len(s) == 4 and s[2] == "xlo":
                half = float(s[1])
        elif section == "Atoms":
            atoms[int(s[0])] = (int(s[1]), float(s[2]), float(s[3]), float(s[4]), float(s[5]), float(s[6]))
    return atoms, types, half


def coefficients(deck):
    """(a, b) -> (kn, eta_n0); b = 0 for the smooth wall's fixes."""
    out = {}
    for name, wall in (("contacts.lmp", False), ("walls.lmp", True)):
        for line in open(os.path.join(deck, name)):
            s = line.split()
            if s[:1] == ["pair_coeff"] and s[3] == "hooke":
                out[(int(s[1]), int(s[2]))] = (float(s[4]), float(s[5]))
            if len(s) > 5 and s[0] == "fix" and s[3] == "wall/gran/region":
                out[(int(s[2].split("_")[1]), 0)] = (float(s[6]), float(s[7]))
    return out


def lammps_tc_e(kn, eta, m):
    tc = math.pi / math.sqrt(kn / m - eta * eta / 4)
    return tc, math.exp(-eta / 2 * tc)


def type_masses(atoms):
    masses = {}
    for t, d, rho, *_ in atoms.values():
        m = rho * math.pi / 6 * d ** 3
        lo, hi = masses.get(t, (m, m))
        masses[t] = (min(lo, m), max(hi, m))
    return masses


def cmd_coefficients(deck, export_json):
    ex = json.load(open(export_json))
    atoms, _, _ = read_data(os.path.join(deck, "bed.data"))
    coeff = coefficients(deck)
    masses = type_masses(atoms)
    wall = max(masses) if ex["particles"]["wall"] else 0
    free = sorted(t for t in masses if t != wall)
    worst_tc = worst_e = 0.0
    for a in free:
        for b in free + [wall]:
            if b and b < a:
                continue
            kn, eta = coeff.get((a, b), (0, 0))
            if b == wall:  # infinite mass: m_eff = m_a
                ends = masses[a]
            else:
                ends = tuple(x * y / (x + y) for x, y in zip(masses[a], masses[b]))
            if (a, b) not in coeff:
                continue
            for m in ends:
                tc, e = lammps_tc_e(kn, eta, m)
                worst_tc = max(worst_tc, abs(tc / ex["collision_time_s"] - 1))
                worst_e = max(worst_e, abs(e / ex["restitution"] - 1))
    n_pairs = len(free) * (len(free) + 1) // 2 + len(free)
    missing = [(a, b) for a in free for b in free + [wall] if (b == wall or b >= a) and (a, b) not in coeff]
    if missing:
        fault("no coefficients for the type pairs %s" % missing[:5])
    print("coefficients: %d types, %d pairs; worst collision time %.4f %%, restitution %.4f %% (export printed %.4f %%, %.4f %%; "
          "tolerance %.3g %%)" % (len(free), n_pairs, 100 * worst_tc, 100 * worst_e, 100 * ex["worst_relative_deviation"]["tc"],
                                 100 * ex["worst_relative_deviation"]["e"], 100 * ex["tolerance"]))
    for got, printed, what in ((worst_tc, ex["worst_relative_deviation"]["tc"], "collision time"),
                               (worst_e, ex["worst_relative_deviation"]["e"], "restitution")):
        if got > ex["tolerance"]:
            fault("%s deviates by %.4f %% > the tolerance" % (what, 100 * got))
        if abs(got - printed) > 1e-6 + 1e-3 * printed:
            fault("%s: the export printed %.6f %%, the deck gives %.6f %%" % (what, 100 * printed, 100 * got))


def run_lammps(lmp, deck, name, text):
    path = os.path.join(deck, name + ".in")
    open(path, "w").write(text)
    subprocess.run(lmp + ["-in", name + ".in", "-log", name + ".log", "-screen", "none"], cwd=deck, check=True)
    return thermo(os.path.join(deck, name + ".log"))


def thermo(log):
    rows, head = [], None
    for line in open(log):
        s = line.split()
        if s[:1] == ["ERROR"] or s[:2] == ["ERROR", "on"]:
            fault("%s: %s" % (log, line.strip()))
        if s[:1] == ["Step"]:
            head = s
            continue
        if head:
            if s[:1] == ["Loop"]:
                head = None
                continue
            try:
                rows.append(dict(zip(head, map(float, s))))
            except ValueError:
                pass
    return rows


def collision(lmp, deck, types, wall_type, ta, tb, da, db, half, tc):
    """e and contact time of a head-on collision at 1 m/s (tb = 0: into the smooth wall along +x, at
    its pole on the axis, where it does not move; tb = wall_type: a rough wall's particle at rest)."""
    dt = tc / 1000
    common = ("units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
              "region box block -%g %g -%g %g -%g %g\ncreate_box %d box\n" % (half, half, half, half, half, half, types))
    if tb:
        ra, rb = da / 2, db / 2
        place = ("create_atoms %d single %.17g 0 0\ncreate_atoms %d single %.17g 0 0\n" % (ta, -ra - 2e-5, tb, rb + 2e-5) +
                 "set atom 1 diameter %.17g density 1308\nset atom 2 diameter %.17g density %s\n" % (da, db, "1e15" if tb == wall_type else "1308"))
        gap = "variable gap equal x[2]-x[1]-%.17g\nvariable v equal vx[2]-vx[1]\n" % (ra + rb)
        walls = ""
    else:
        R = float([l.split()[6] for l in open(os.path.join(deck, "walls.lmp")) if l.startswith("region ")][0])
        place = "create_atoms %d single %.17g 0 0\nset atom 1 diameter %.17g density 1308\n" % (ta, R - da / 2 - 2e-5, da)
        gap = "variable gap equal %.17g-x[1]-%.17g\nvariable v equal -vx[1]\n" % (R, da / 2)
        walls = "include walls.lmp\n"
    text = (common + place + "velocity all set 0 0 0\n" +
            ("set atom 1 vx 0.5\nset atom 2 vx -0.5\n" if tb else "set atom 1 vx 1.0\n") +
            "include contacts.lmp\nneighbor 0.001 bin\nneigh_modify every 1 delay 0 check yes\n" + walls +
            "fix 1 all nve/sphere\ntimestep %.17g\n" % dt + gap +
            "thermo_style custom step v_gap v_v\nthermo_modify format float %.15g\nthermo 1\nrun " + str(int(3 * tc / dt)) + "\n")
    rows = run_lammps(lmp, deck, "collide_%d_%d_%d" % (ta, tb, int(da * 1e9)), text)
    touching = [r for r in rows if r["v_gap"] < 0]
    e = -rows[-1]["v_v"] / rows[0]["v_v"]
    return e, len(touching) * dt


def cmd_collisions(deck, lmp):
    atoms, types, half = read_data(os.path.join(deck, "bed.data"))
    coeff = coefficients(deck)
    masses = type_masses(atoms)
    diam = {}
    for t, d, *_ in atoms.values():
        lo, hi = diam.get(t, (d, d))
        diam[t] = (min(lo, d), max(hi, d))
    ours = [l for l in open(os.path.join(deck, "contacts.lmp")) if "(tc = " in l][0]  # "... (tc = T s, e = E) ..."
    tc0 = float(ours.split("(tc = ")[1].split()[0])
    e0 = float(ours.split(", e = ")[1].split(")")[0])
    free = sorted(t for t in masses if (t, t) in coeff and coeff[(t, t)][0] > 0)
    wall_type = types if (types, types) in coeff and coeff[(types, types)][0] == 0 else 0
    lo, hi = free[0], free[-1]
    cases = [(lo, lo, 0), (lo, lo, 1), (hi, hi, 1), (lo, hi, 0), (lo, hi, 1)]
    wall = wall_type if wall_type else 0
    if (lo, wall) in coeff:
        cases += [(lo, wall, 0), (hi, wall, 1)]
    for ta, tb, end in cases:
        da = diam[ta][end]
        db = diam[tb][end] if tb else 0
        e, t = collision(lmp, deck, types, wall_type, ta, tb, da, db, half, tc0)
        ma = 1308 * math.pi / 6 * da ** 3
        mb = (1e15 if tb == wall_type else 1308) * math.pi / 6 * db ** 3
        m = ma if not tb else ma * mb / (ma + mb)
        kn, eta = coeff[(ta, tb)]
        tcf, ef = lammps_tc_e(kn, eta, m)
        print("collision %2d-%-4s d %.4f+%.4f mm: e %.5f (equation %.5f, ours %.5f), contact %.6g s (equation %.6g, ours %.6g)" %
              (ta, tb or "wall", da * 1e3, db * 1e3, e, ef, e0, t, tcf, tc0))
        if abs(e / ef - 1) > 3e-3 or abs(t / tcf - 1) > 3e-3:
            fault("types %d-%s: LAMMPS's collision is not its equation's" % (ta, tb or "wall"))
        if abs(e / e0 - 1) > 0.013 or abs(t / tc0 - 1) > 0.013:
            fault("types %d-%s: more than the tolerance + 0.3 %% from ours" % (ta, tb or "wall"))


def cmd_run_log(log, atoms, omega):
    rows = thermo(log)
    if not rows:
        fault(log + ": no thermo output")
        return
    bad = [r for r in rows if int(r["Atoms"]) != atoms]
    if bad:
        fault("%s: %d atoms at step %d, not %d" % (log, bad[0]["Atoms"], bad[0]["Step"], atoms))
    last = rows[-1]
    rate = last["v_theta"] / last["Time"] if last["Time"] > 0 else float("nan")
    print("run-log %s: %d atoms at every thermo step to step %d; wall angle %.9g rad at t = %.6g s: %.9g rad/s (omega %.9g)" %
          (os.path.basename(log), atoms, last["Step"], last["v_theta"], last["Time"], rate, omega))
    if not abs(rate / omega - 1) < 1e-6:
        fault("the wall turns at %.9g rad/s, not %.9g" % (rate, omega))


def frames(path):
    """step -> {id: [x, y, z, vx, vy, vz, wx, wy, wz]}, and the column names."""
    out, lines, k = {}, open(path).read().splitlines(), 0
    while k < len(lines):
        if lines[k] == "ITEM: TIMESTEP":
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            head = lines[k + 8].split()[2:]
            rows = {}
            for line in lines[k + 9:k + 9 + n]:
                v = dict(zip(head, map(float, line.split())))
                rows[int(v["id"])] = v
            out[step] = rows
            k += 9 + n
        else:
            k += 1
    return out


def cmd_same_frames(a, b):
    fa, fb = frames(a), frames(b)
    if sorted(fa) != sorted(fb):
        fault("the dumps have different steps")
        return
    worst = 0.0
    for s in fa:
        if sorted(fa[s]) != sorted(fb[s]):
            fault("step %d: different atoms" % s)
            return
        for i in fa[s]:
            worst = max(worst, max(abs(fa[s][i][c] - fb[s][i][c]) for c in "xyz"))
    print("same-frames: %d frames of %d atoms; positions agree to %.3g m" % (len(fa), len(fa[max(fa)]), worst))
    if worst > 1e-9:
        fault("1 and 2 ranks differ by %.3g m" % worst)


def cmd_wall_probe(deck, lmp):
    atoms, types, half = read_data(os.path.join(deck, "bed.data"))
    R = float([l.split()[6] for l in open(os.path.join(deck, "walls.lmp")) if l.startswith("region ")][0])
    omega = float([l.split()[3] for l in open(os.path.join(deck, "walls.lmp")) if l.startswith("variable omega")][0])
    t, d = min((a[0], a[1]) for a in atoms.values())
    dt = float([l.split()[1] for l in open(os.path.join(deck, "tumbler.in")) if l.startswith("timestep")][0])
    text = ("units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
            "region box block -%g %g -%g %g -%g %g\ncreate_box %d box\n" % (half, half, half, half, half, half, types) +
            "create_atoms %d single 0 0 %.17g\nset atom 1 diameter %.17g density 1308\n" % (t, -(R - d / 2), d) +
            "include contacts.lmp\nneighbor 0.0002 bin\nneigh_modify every 1 delay 0 check yes\ntimestep %.17g\n" % dt +
            "fix 1 all nve/sphere\nfix 2 all gravity 9.81 vector 0 0 -1\ninclude walls.lmp\n"
            "compute w all property/atom omegax\ncompute wx all reduce sum c_w\nvariable vy equal vy[1]\n"
            "thermo_style custom step time c_wx v_vy\nthermo_modify format float %.12g\nthermo 20\n"
            "run " + str(int(round(1.0 / dt))) + "\n")
    rows = [r for r in run_lammps(lmp, deck, "wall_probe", text) if r["Time"] >= 0.2]
    # In contact at the bottom, the contact point moves at v_y + omega_x r; the wall there at omega R.
    u = sum(r["v_vy"] + r["c_wx"] * d / 2 for r in rows) / len(rows)
    print("wall-probe: a %.4g mm particle on the smooth wall, mean contact-point speed %.6g m/s over 0.2-1 s; omega R = %.6g m/s"
          % (d * 1e3, u, omega * R))
    if abs(u / (omega * R) - 1) > 1e-3:
        fault("the smooth wall's surface does not move at omega x r")


def cmd_rough_wall(deck, dump):
    atoms, types, _ = read_data(os.path.join(deck, "bed.data"))
    omega = float([l.split()[3] for l in open(os.path.join(deck, "walls.lmp")) if l.startswith("variable omega")][0])
    dt = float([l.split()[1] for l in open(os.path.join(deck, "tumbler.in")) if l.startswith("timestep")][0])
    wall = {i: a for i, a in atoms.items() if a[0] == types}
    worst_x = worst_v = worst_w = 0.0
    steps = frames(dump)
    for step, rows in steps.items():
        th = omega * step * dt
        c, s = math.cos(th), math.sin(th)
        for i, a in wall.items():
            x0, y0, z0 = a[3:6]
            y, z = c * y0 - s * z0, s * y0 + c * z0
            r = rows[i]
            worst_x = max(worst_x, abs(r["x"] - x0), abs(r["y"] - y), abs(r["z"] - z))
            worst_v = max(worst_v, abs(r["vx"]), abs(r["vy"] + omega * r["z"]), abs(r["vz"] - omega * r["y"]))
            worst_w = max(worst_w, abs(r["omegax"] - omega), abs(r["omegay"]), abs(r["omegaz"]))
    print("rough-wall: %d wall particles in %d frames to step %d: positions within %.3g m of the rigid rotation, velocity within "
          "%.3g m/s of omega x r, spin within %.3g rad/s of omega = %.9g" % (len(wall), len(steps), max(steps), worst_x, worst_v,
                                                                           worst_w, omega))
    if worst_x > 1e-10 or worst_v > 1e-9 or worst_w > 1e-9:
        fault("the rough wall does not turn rigidly at omega")
    if max(steps) == 0:
        fault("no frame after step 0")


def main(argv):
    cmd, args = argv[1], argv[2:]
    if cmd == "coefficients":
        cmd_coefficients(*args)
    elif cmd == "collisions":
        cmd_collisions(args[0], args[1:])
    elif cmd == "run-log":
        cmd_run_log(args[0], int(args[1]), float(args[2]))
    elif cmd == "same-frames":
        cmd_same_frames(*args)
    elif cmd == "wall-probe":
        cmd_wall_probe(args[0], args[1:])
    elif cmd == "rough-wall":
        cmd_rough_wall(*args)
    else:
        sys.exit("check_deck.py: unknown subcommand " + cmd)
    sys.exit(1 if faults else 0)


if __name__ == "__main__":
    main(sys.argv)
