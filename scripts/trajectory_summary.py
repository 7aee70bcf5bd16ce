#!/usr/bin/env python3
"""Numbers behind the averaged trajectories of a run file (paper Figs. 9 and 10, Sec. III C).

For each start point and species: trajectories averaged, the first pass's end time, the net axial
drift at its end (poleward positive, with its SE), the largest poleward excursion before that end
(the trajectory's curvature: how far it bows toward the pole and comes back). Poleward is +x for
x0 >= 0. Reads the file with h5dump (no numpy).
    python3 scripts/trajectory_summary.py RUN.h5 [--markdown]
"""
import re
import subprocess
import sys


def dataset(path, name):
    out = subprocess.run(["h5dump", "-d", name, "-y", "-w", "0", path], capture_output=True, text=True,
                         check=True).stdout
    body = out.split("DATA {", 1)[1].rsplit("}", 2)[0]
    return [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf", body)]


def main():
    path = sys.argv[1]
    md = "--markdown" in sys.argv
    st = {k: dataset(path, "/trajectory_starts/" + k) for k in
          ("point", "species", "x0_m", "started", "ended", "end_tau_s", "end_dx_m", "end_dx_se_m")}
    tau = dataset(path, "/trajectories/tau_s")
    rows = []
    for k in range(len(st["point"])):
        p, sp = int(st["point"][k]), int(st["species"][k])
        name = "p%d_%s" % (p, "large" if sp else "small")
        dx = dataset(path, "/trajectories/%s_dx_m" % name)
        x0 = st["x0_m"][k]
        pole = 1.0 if x0 >= 0 else -1.0
        end = st["end_tau_s"][k]
        before = [i for i, t in enumerate(tau) if t <= end] if end == end else []
        excursion = max((pole * dx[i] for i in before), default=float("nan"))
        # Points 0-3 start at the middle of the surface chord, 4-7 halfway up it (upstream).
        start = "upstream" if p >= 4 else "mid-chord"
        rows.append((x0, start, "large" if sp else "small", int(st["started"][k]), int(st["ended"][k]), end,
                     pole * st["end_dx_m"][k], st["end_dx_se_m"][k], excursion))
    head = ("x0 [mm]", "start", "species", "averaged", "ended", "pass [s]", "net drift [mm]", "SE [mm]",
            "poleward excursion [mm]")
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + " --- |" * len(head))
    else:
        print("  ".join(head))
    for r in sorted(rows):
        cells = ["%.1f" % (r[0] * 1e3), r[1], r[2], "%d" % r[3], "%d" % r[4], "%.2f" % r[5], "%+.2f" % (r[6] * 1e3),
                 "%.2f" % (r[7] * 1e3), "%.2f" % (r[8] * 1e3)]
        print(("| " + " | ".join(cells) + " |") if md else "  ".join(cells))


if __name__ == "__main__":
    main()
