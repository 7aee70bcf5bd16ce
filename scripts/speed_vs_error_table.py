#!/usr/bin/env python3
"""Table and plot of the speed-against-error study (scripts/speed-vs-error.sh).

For every setting (collision time tc, tc/dt) and seed it reads the run's summary (log) and its
per-pass drift table (CSV), then prints, per setting, the mean over seeds with its standard
error and the difference from the reference setting (tc = 1e-4 s, tc/dt = 50: the paper's) in
units of the reference's seed-to-seed standard deviation. Writes a markdown table and a gnuplot
picture.   python3 scripts/speed_vs_error_table.py [DIR] [--md OUT.md] [--png OUT.png]
"""
import csv
import glob
import math
import os
import re
import subprocess
import sys

REFERENCE = (1e-4, 50)
OBSERVABLES = [  # key, label, unit, scale to that unit
    ("angle", "angle of repose", "deg", 1.0),
    ("layer", "flowing layer", "mm", 1.0),
    ("speed", "surface speed", "mm/s", 1000.0),
    ("drift", "poleward drift L−S per pass", "mm", 1000.0),
    ("index", "I, last 2 s", "", 1.0),
]


def read_run(log_path):
    text = open(log_path).read()
    run = {}
    m = re.search(r"angle of repose\s+([\d.]+) deg\s+flowing layer ([\d.]+) mm\s+surface speed ([\d.]+) m/s", text)
    if not m:
        return None
    run["angle"], run["layer"], run["speed"] = map(float, m.groups())
    m = re.search(r"I = ([-+\d.e]+) \+- [\d.e]+ over the last", text)
    run["index"] = float(m.group(1))
    m = re.search(r"particles\s+(\d+) small \+ (\d+) large", text)
    run["particles"] = int(m.group(1)) + int(m.group(2))
    m = re.search(r"rotation, ([\d.e+]+) particle-steps/s", text)
    run["rate"] = float(m.group(1))
    run["drift"] = poleward_drift(log_path[: -len(".log")] + "_drift.csv")
    return run


def poleward_drift(csv_path):
    """Pass-weighted mean of sign(x)·Δx, large minus small: > 0 when large particles drift to the
    poles relative to small ones (the LSL tendency)."""
    sums = {"small": [0.0, 0.0], "large": [0.0, 0.0]}
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            x = float(row["x_m"])
            sign = 1.0 if x > 0 else -1.0
            for sp in ("small", "large"):
                n = float(row["n_" + sp])
                sums[sp][0] += n * sign * float(row["mean_dx_%s_m" % sp])
                sums[sp][1] += n
    return sums["large"][0] / sums["large"][1] - sums["small"][0] / sums["small"][1]


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, sd / math.sqrt(n), sd


def main():
    args = sys.argv[1:]
    folder = "out/speed-vs-error"
    md_out = png_out = None
    while args:
        a = args.pop(0)
        if a == "--md":
            md_out = args.pop(0)
        elif a == "--png":
            png_out = args.pop(0)
        else:
            folder = a
    groups = {}
    for log in sorted(glob.glob(os.path.join(folder, "r25-tc*-n*-s*.log"))):
        m = re.search(r"tc([\d.]+)-n(\d+)-s(\d+)\.log$", log)
        tc, ratio = float(m.group(1)), int(m.group(2))
        run = read_run(log)
        if run is not None and os.path.exists(log[:-4] + ".h5"):
            groups.setdefault((tc, ratio), []).append(run)
    if REFERENCE not in groups:
        sys.exit("speed_vs_error_table: no finished reference runs (tc = 1e-4 s, tc/dt = 50) in " + folder)
    ref = {k: mean_se([r[k] for r in groups[REFERENCE]]) for k, *_ in OBSERVABLES}

    head = "| Δt_c [s] | Δt_c/Δt | seeds | steps per simulated s | cost vs the paper's |"
    for _, label, unit, _ in OBSERVABLES:
        head += " %s%s |" % (label, " [%s]" % unit if unit else "")
    lines = [head, "|" + " --- |" * (5 + len(OBSERVABLES))]
    rows = []
    for (tc, ratio), runs in sorted(groups.items(), key=lambda kv: (-kv[0][0], kv[0][1])):
        # Cost: steps per simulated second (the wall time of a step is the same for all settings
        # of one scene; measured rates on a shared machine are too noisy to compare).
        cost = ratio / tc
        line = "| %g | %d | %d | %.0f | %.3g |" % (tc, ratio, len(runs), cost, cost / (REFERENCE[1] / REFERENCE[0]))
        row = {"tc": tc, "ratio": ratio, "cost": cost}
        for key, _, _, scale in OBSERVABLES:
            m, se, _ = mean_se([r[key] for r in runs])
            ref_m, _, ref_sd = ref[key]
            z = (m - ref_m) / ref_sd if ref_sd > 0 else float("nan")
            row[key] = z
            se_text = "" if math.isnan(se) else " ± %.3g" % (se * scale)
            z_text = "" if (tc, ratio) == REFERENCE else " (%+.1fσ)" % z
            line += " %.4g%s%s |" % (m * scale, se_text, z_text)
        lines.append(line)
        rows.append(row)
    table = "\n".join(lines)
    print(table)
    print("\n(σ: the reference setting's seed-to-seed standard deviation; ± the standard error over seeds)")
    if md_out:
        with open(md_out, "w") as f:
            f.write(table + "\n")
    if png_out:
        plot(rows, png_out)


def plot(rows, png_out):
    data = png_out + ".dat"
    with open(data, "w") as f:
        f.write("# cost " + " ".join(k for k, *_ in OBSERVABLES) + " label\n")
        for r in rows:
            f.write("%g %s \"%g/%d\"\n" % (r["cost"], " ".join("%g" % abs(r[k]) for k, *_ in OBSERVABLES), r["tc"], r["ratio"]))
    cols = ", ".join("'%s' using 1:%d with points pt %d ps 1.5 title '%s'" % (data, i + 2, 4 + 2 * i, label)
                     for i, (_, label, _, _) in enumerate(OBSERVABLES))
    script = """set terminal pngcairo size 900,600
set output '%s'
set logscale x
set xlabel 'cost: steps per simulated second'
set ylabel '|difference from the paper settings| / seed-to-seed SD'
set yrange [-0.5:*]
set key top right
set grid
set xrange [1.5e4:7e5]
plot %s, '%s' using 1:(-0.25):%d with labels font ',8' notitle, 1 with lines dt 2 lc 'gray' title '1 SD'
""" % (png_out, cols, data, len(OBSERVABLES) + 2)
    subprocess.run(["gnuplot"], input=script.encode(), check=True)
    os.remove(data)


if __name__ == "__main__":
    main()
