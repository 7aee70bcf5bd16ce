#!/usr/bin/python3
"""Numbers behind the averaged trajectories of a run file (paper Figs. 9 and 10, Sec. III C).

For each start point and species: trajectories averaged, the first pass's end time, the net axial
drift at its end (poleward positive, with its SE), the largest poleward excursion before that end
(the trajectory's curvature: how far it bows toward the pole and comes back). Poleward is +x for
x0 >= 0. Reads the file's /trajectory_starts and /trajectories through python/tumbler_io.py (h5py
and numpy: Debian's python3-h5py, python3-numpy, for /usr/bin/python3); a run that has not
finished (.partial, complete = 0) is refused unless --allow-partial is given.
    /usr/bin/python3 scripts/trajectory_summary.py RUN.h5 [--markdown] [--allow-partial]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402

STARTS = ("point", "species", "x0_m", "started", "ended", "end_tau_s", "end_dx_m", "end_dx_se_m")
UNITS = {"x0_m": "m", "end_tau_s": "s", "end_dx_m": "m", "end_dx_se_m": "m"}


def column(table, path, group, name, unit=None):
    """Dataset `name` of the column group as a list of Python floats; exits naming what is missing."""
    if name not in table:
        sys.exit("trajectory_summary.py: %s has no /%s/%s" % (path, group, name))
    q = table[name]
    if unit is not None and q.unit != unit:
        sys.exit("trajectory_summary.py: %s /%s/%s is in %r, not %s" % (path, group, name, q.unit, unit))
    return q.values.astype(float).tolist()


def main():
    args = sys.argv[1:]
    md = "--markdown" in args
    allow_partial = "--allow-partial" in args
    paths = [a for a in args if a not in ("--markdown", "--allow-partial")]
    if len(paths) != 1 or paths[0].startswith("--"):
        sys.exit(__doc__)
    path = paths[0]
    if not os.path.isfile(path):
        sys.exit("trajectory_summary.py: %s: no such file" % path)
    try:
        starts = tio.read_table(path, "trajectory_starts", allow_partial)
        traj = tio.read_table(path, "trajectories", allow_partial)
    except (ValueError, KeyError, OSError) as e:
        msg = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        sys.exit("trajectory_summary.py: %s" % msg.replace("pass allow_partial=True", "pass --allow-partial"))
    st = {k: column(starts, path, "trajectory_starts", k, UNITS.get(k)) for k in STARTS}
    tau = column(traj, path, "trajectories", "tau_s", "s")
    rows = []
    for k in range(len(st["point"])):
        p, sp = int(st["point"][k]), int(st["species"][k])
        name = "p%d_%s" % (p, "large" if sp else "small")
        dx = column(traj, path, "trajectories", "%s_dx_m" % name, "m")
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
