#!/usr/bin/env python3
"""Table of the re-sort against seed-to-seed noise study (scripts/resort-noise.sh).

For re-sorting off and on it reads every seed's summary and drift table (as the speed-against-
error table does), prints the mean over seeds with its standard error and the seed-to-seed
standard deviation, and the difference on − off in units of its standard error
(sqrt(se_on² + se_off²)): |z| below ~2 is what two ensembles of the same physics give.
   python3 scripts/resort_noise_table.py [DIR] [--md OUT.md]
"""
import glob
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed_vs_error_table import OBSERVABLES, mean_se, read_run  # noqa: E402


def main():
    args = sys.argv[1:]
    folder, md_out = "out/resort-noise", None
    while args:
        a = args.pop(0)
        if a == "--md":
            md_out = args.pop(0)
        else:
            folder = a
    groups = {}
    for log in sorted(glob.glob(os.path.join(folder, "r25-resort*-s*.log"))):
        every = int(re.search(r"resort(\d+)-s\d+\.log$", log).group(1))
        run = read_run(log)
        if run is not None and os.path.exists(log[:-4] + ".h5"):
            groups.setdefault(every, []).append(run)
    if sorted(groups) != [0, 2000] or min(len(g) for g in groups.values()) < 2:
        sys.exit("resort_noise_table: need at least two finished seeds with re-sorting off and on in " + folder)
    lines = ["| observable | off: mean ± se (sd) | on, every 2000 steps: mean ± se (sd) | on − off | z |",
             "| --- | --- | --- | --- | --- |"]
    for key, label, unit, scale in OBSERVABLES:
        off, on = (mean_se([r[key] * scale for r in groups[e]]) for e in (0, 2000))
        diff = on[0] - off[0]
        z = diff / math.hypot(on[1], off[1])
        label = "I, mean over the last half" if key == "index" else label
        name = label + (" [%s]" % unit if unit else "")
        lines.append("| %s | %.4g ± %.2g (%.2g) | %.4g ± %.2g (%.2g) | %+.3g | %+.1f |"
                     % (name, off[0], off[1], off[2], on[0], on[1], on[2], diff, z))
    lines.append("")
    lines.append("seeds: %d off, %d on" % (len(groups[0]), len(groups[2000])))
    table = "\n".join(lines)
    print(table)
    if md_out:
        with open(md_out, "w") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    main()
