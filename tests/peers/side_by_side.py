#!/usr/bin/python3
"""LAMMPS beside our engine from the same bed, judged against the spread between two of our seeds
(docs/scaling-out.md, "Side by side"; not in CI: it needs hours of LAMMPS and of ours).

    /usr/bin/python3 tests/peers/side_by_side.py OURS_SEED1.h5 OURS_SEED2.h5 LAMMPS.h5 [--from 1.0]

OURS_SEED1 and LAMMPS start from the same bed (export-lammps's bed.txt and bed.data); OURS_SEED2 is
our run of another seed (its own bed). Prints, as Markdown: I(t) every second; the time means
(from --from, default a quarter turn, with the standard error of 5 block means) of the angle of
repose, flowing-layer thickness, surface speed and wall co-rotation; and the early drift tables
(per-pass mean axial displacement per entry bin, both species), each difference in units of the
combined standard error. The verdict per quantity: |LAMMPS - ours| against |seed 2 - seed 1|.
"""
import argparse
import math

import h5py
import numpy as np


def series(path):
    with h5py.File(path, "r") as f:
        return {k: np.array(v) for k, v in f["series"].items()}


def drift(path, group):
    with h5py.File(path, "r") as f:
        g = f[group]
        return {k: np.array(v) for k, v in g.items()}, int(g.attrs["passes"])


def block_mean(t, v, t0, blocks=5):
    keep = (t >= t0) & np.isfinite(v)
    t, v = t[keep], v[keep]
    edges = np.linspace(t[0], t[-1] + 1e-12, blocks + 1)
    means = [v[(t >= a) & (t < b)].mean() for a, b in zip(edges[:-1], edges[1:])]
    return float(np.mean(means)), float(np.std(means, ddof=1) / math.sqrt(blocks))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ours1")
    ap.add_argument("ours2")
    ap.add_argument("lammps")
    ap.add_argument("--from", dest="t0", type=float, default=1.0)
    a = ap.parse_args()
    runs = {"ours s1": a.ours1, "ours s2": a.ours2, "LAMMPS": a.lammps}
    s = {k: series(p) for k, p in runs.items()}
    t_end = min(float(v["time"][-1]) for v in s.values())

    print("### I(t)\n\n| t [s] | ours s1 | ours s2 | LAMMPS | LAMMPS - s1 | s2 - s1 |\n|---|---|---|---|---|---|")
    for t in np.arange(1.0, t_end + 1e-9, 1.0):
        i = {k: float(np.interp(t, v["time"], v["segregation_index"])) for k, v in s.items()}
        print("| %g | %+.4f | %+.4f | %+.4f | %+.4f | %+.4f |" % (t, i["ours s1"], i["ours s2"], i["LAMMPS"],
                                                                i["LAMMPS"] - i["ours s1"], i["ours s2"] - i["ours s1"]))
    common = s["ours s1"]["time"]
    common = common[common <= t_end]
    dl = np.interp(common, s["LAMMPS"]["time"], s["LAMMPS"]["segregation_index"]) - np.interp(common, s["ours s1"]["time"], s["ours s1"]["segregation_index"])
    d2 = np.interp(common, s["ours s2"]["time"], s["ours s2"]["segregation_index"]) - np.interp(common, s["ours s1"]["time"], s["ours s1"]["segregation_index"])
    print("\nRMS over 0-%g s: |LAMMPS - s1| %.4f, |s2 - s1| %.4f; largest %.4f and %.4f\n" %
          (t_end, np.sqrt(np.mean(dl ** 2)), np.sqrt(np.mean(d2 ** 2)), np.abs(dl).max(), np.abs(d2).max()))

    print("### Time means from t = %g s (± SE of 5 block means)\n" % a.t0)
    print("| quantity | ours s1 | ours s2 | LAMMPS | LAMMPS - s1 | s2 - s1 | within the seeds' spread? |\n|---|---|---|---|---|---|---|")
    for key, scale, unit in (("angle_of_repose_deg", 1, "deg"), ("flowing_layer_m", 1e3, "mm"),
                             ("surface_speed_m_s", 1e3, "mm/s"), ("wall_corotation", 1, ""), ("core_segregation", 1, "")):
        m = {k: block_mean(v["time"], v[key], a.t0) for k, v in s.items()}
        dl, d2 = m["LAMMPS"][0] - m["ours s1"][0], m["ours s2"][0] - m["ours s1"][0]
        se_l = math.hypot(m["LAMMPS"][1], m["ours s1"][1])
        # Within the spread: no farther from ours than our other seed is, or than twice the SE.
        verdict = "yes" if abs(dl) <= max(abs(d2), 2 * se_l) else "no"
        print("| %s [%s] | %.4g ± %.2g | %.4g ± %.2g | %.4g ± %.2g | %+.3g | %+.3g | %s |" % (
            key, unit or "1", scale * m["ours s1"][0], scale * m["ours s1"][1], scale * m["ours s2"][0], scale * m["ours s2"][1],
            scale * m["LAMMPS"][0], scale * m["LAMMPS"][1], scale * dl, scale * d2, verdict))

    print("\n### Early drift tables (entries in 2-6 s): mean axial displacement per pass [mm] ± SE\n")
    d = {k: drift(p, "drift_early") for k, p in runs.items()}
    print("passes: " + ", ".join("%s %d" % (k, v[1]) for k, v in d.items()) + "\n")
    print("| x [mm] | species | ours s1 | ours s2 | LAMMPS | (L - s1)/SE | (s2 - s1)/SE |\n|---|---|---|---|---|---|---|")
    z = {"L": [], "2": []}
    for species in ("small", "large"):
        tabs = {k: dict(zip(np.round(v[0]["x_m"], 9), zip(v[0]["mean_dx_%s_m" % species], v[0]["se_dx_%s_m" % species])))
                for k, v in d.items()}
        for x in sorted(set(tabs["ours s1"]) & set(tabs["ours s2"]) & set(tabs["LAMMPS"])):
            (m1, e1), (m2, e2), (ml, el) = tabs["ours s1"][x], tabs["ours s2"][x], tabs["LAMMPS"][x]
            zl, z2 = (ml - m1) / math.hypot(el, e1), (m2 - m1) / math.hypot(e2, e1)
            z["L"].append(zl)
            z["2"].append(z2)
            print("| %+.1f | %s | %+.3f ± %.3f | %+.3f ± %.3f | %+.3f ± %.3f | %+.2f | %+.2f |" % (
                1e3 * x, species, 1e3 * m1, 1e3 * e1, 1e3 * m2, 1e3 * e2, 1e3 * ml, 1e3 * el, zl, z2))
    for k, name in (("L", "LAMMPS - s1"), ("2", "s2 - s1")):
        v = np.array(z[k])
        if len(v):
            print("\n%s: %d bins, RMS of the differences in SE %.2f, |z| > 2 in %d" % (
                name, len(v), np.sqrt(np.mean(v ** 2)), int(np.sum(np.abs(v) > 2))), end="")
        else:
            print("\n%s: no bin with 5 passes of each species in all three tables" % name, end="")
    print()


if __name__ == "__main__":
    main()
