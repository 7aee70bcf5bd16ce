#!/usr/bin/env python3
"""Table of a change of the arithmetic against seed-to-seed noise (scripts/resort-noise.sh).

For the two variants (re-sorting off and on; or the default and the FMA build) it reads every
seed's summary and drift table (as the speed-against-error table does), prints the mean over
seeds with its standard error and the seed-to-seed standard deviation, and the difference
(second − first) in units of its standard error (sqrt(se_1² + se_2²)): |z| below ~2 is what two ensembles of the same physics give.
   python3 scripts/resort_noise_table.py [DIR] [--pair resort|fma] [--md OUT.md]
"""
import glob
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed_vs_error_table import OBSERVABLES, mean_se, read_run  # noqa: E402


# The two variants of each pair (scripts/resort-noise.sh): run-name keys and column labels.
PAIRS = {"resort": ("resort0", "resort2000", "off", "on, every 2000 steps"),
         "fma": ("fma0", "fma1", "default build", "FMA build")}


def main():
    args = sys.argv[1:]
    folder, md_out, pair = "out/resort-noise", None, "resort"
    while args:
        a = args.pop(0)
        if a == "--md":
            md_out = args.pop(0)
        elif a == "--pair":
            pair = args.pop(0)
        else:
            folder = a
    a_key, b_key, a_label, b_label = PAIRS[pair]
    groups = {}
    for log in sorted(glob.glob(os.path.join(folder, "r25-*-s*.log"))):
        variant = re.search(r"r25-(\w+)-s\d+\.log$", log).group(1)
        run = read_run(log)
        if variant in (a_key, b_key) and run is not None and os.path.exists(log[:-4] + ".h5"):
            groups.setdefault(variant, []).append(run)
    if len(groups) != 2 or min(len(g) for g in groups.values()) < 2:
        sys.exit("resort_noise_table: need at least two finished seeds of %s and %s in %s" % (a_key, b_key, folder))
    lines = ["| observable | %s: mean ± se (sd) | %s: mean ± se (sd) | difference | z |" % (a_label, b_label),
             "| --- | --- | --- | --- | --- |"]
    for key, label, unit, scale in OBSERVABLES:
        off, on = (mean_se([r[key] * scale for r in groups[e]]) for e in (a_key, b_key))
        diff = on[0] - off[0]
        z = diff / math.hypot(on[1], off[1])
        label = "I, mean over the last half" if key == "index" else label
        name = label + (" [%s]" % unit if unit else "")
        lines.append("| %s | %.4g ± %.2g (%.2g) | %.4g ± %.2g (%.2g) | %+.3g | %+.1f |"
                     % (name, off[0], off[1], off[2], on[0], on[1], on[2], diff, z))
    lines.append("")
    lines.append("seeds: %d %s, %d %s" % (len(groups[a_key]), a_label, len(groups[b_key]), b_label))
    table = "\n".join(lines)
    print(table)
    if md_out:
        with open(md_out, "w") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    main()
