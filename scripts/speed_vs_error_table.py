#!/usr/bin/python3
"""Table and plot of the speed-against-error study (scripts/speed-vs-error.sh).

For every setting (collision time tc, tc/dt) and seed it reads the run's summary (log) and its
per-pass drift table (CSV), then prints, per setting, the mean over seeds with its standard
error and the difference from the reference setting (tc = 1e-4 s, tc/dt = 50: the paper's) in
units of the reference's seed-to-seed standard deviation. Writes a markdown table and a
matplotlib picture (--png: python/tumbler_plot.py's figures and rules; Debian python3-matplotlib,
for /usr/bin/python3; the table alone needs only Python).
    /usr/bin/python3 scripts/speed_vs_error_table.py [DIR] [--md OUT.md] [--png OUT.png] [--force]
An existing OUT.md or OUT.png is refused without --force, and with --force replaced only when this
program wrote it (a table starting with its header line; a PNG carrying Software = tumbler); both
are checked before anything is read, written to a temporary file beside them and renamed into place.
"""
import csv
import glob
import math
import os
import re
import sys
import tempfile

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


def table_header():
    head = "| Δt_c [s] | Δt_c/Δt | seeds | steps per simulated s | cost vs the paper's |"
    for _, label, unit, _ in OBSERVABLES:
        head += " %s%s |" % (label, " [%s]" % unit if unit else "")
    return head


def claim_table(path, force, inputs):
    """Refuse an --md output that may not be written (the project's rule, docs/reliability.md):
    an existing file only with --force, and then only a table this program wrote (its first line
    is table_header()); never a folder or an input. Returns whether a file is to be replaced."""
    for i in inputs:
        if os.path.exists(path) and os.path.samefile(path, i):
            sys.exit("speed_vs_error_table: %s is an input (%s); refusing to write onto it" % (path, i))
    if not os.path.lexists(path):
        return False
    if not os.path.isfile(path):
        sys.exit("speed_vs_error_table: %s is not a regular file; refusing to replace it" % path)
    if not force:
        sys.exit("speed_vs_error_table: %s exists; refusing to overwrite it (use --force to replace it)" % path)
    with open(path, encoding="utf-8", errors="replace") as f:
        first = f.readline().rstrip("\n")
    if first != table_header():
        sys.exit("speed_vs_error_table: %s exists and is not a table this program wrote; refusing to replace it, "
                 "also with --force" % path)
    return True


def write_table(path, text, replace):
    """Write `text` to a temporary file beside `path` and rename it into place (over an existing
    file only when `replace`, else only if `path` still does not exist)."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        if replace:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)      # fails if the name appeared meanwhile: never clobbers
            except FileExistsError:
                sys.exit("speed_vs_error_table: %s appeared meanwhile; refusing to overwrite it" % path)
            os.unlink(tmp)
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)


def main():
    args = sys.argv[1:]
    folder = "out/speed-vs-error"
    md_out = png_out = None
    force = False
    while args:
        a = args.pop(0)
        if a == "--md":
            md_out = args.pop(0)
        elif a == "--png":
            png_out = args.pop(0)
        elif a == "--force":
            force = True
        else:
            folder = a
    logs = sorted(glob.glob(os.path.join(folder, "r25-tc*-n*-s*.log")))
    inputs = logs + [log[:-len(".log")] + "_drift.csv" for log in logs]
    # Every output is checked before anything is read: a refusal costs nothing.
    md_replace = claim_table(md_out, force, inputs) if md_out else None
    if png_out:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
        try:  # matplotlib only for the picture (resort_noise_table.py imports this file)
            import tumbler_plot as tp
        except ImportError as e:
            sys.exit("speed_vs_error_table: --png needs python/tumbler_plot.py's matplotlib, numpy and h5py (%s): "
                     "run it with /usr/bin/python3 (Debian python3-matplotlib python3-h5py)" % e)
        try:
            png_replace = tp.claim_output(png_out, "png", force, inputs)
        except tp.BadInput as e:
            sys.exit("speed_vs_error_table: %s" % e)
    groups = {}
    for log in logs:
        m = re.search(r"tc([\d.]+)-n(\d+)-s(\d+)\.log$", log)
        tc, ratio = float(m.group(1)), int(m.group(2))
        run = read_run(log)
        if run is not None and os.path.exists(log[:-4] + ".h5"):
            groups.setdefault((tc, ratio), []).append(run)
    if REFERENCE not in groups:
        sys.exit("speed_vs_error_table: no finished reference runs (tc = 1e-4 s, tc/dt = 50) in " + folder)
    ref = {k: mean_se([r[k] for r in groups[REFERENCE]]) for k, *_ in OBSERVABLES}

    lines = [table_header(), "|" + " --- |" * (5 + len(OBSERVABLES))]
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
        write_table(md_out, table + "\n", md_replace)
    if png_out:
        try:
            tp.write_figure(figure(rows), png_out, "png", png_replace, title="speed against error")
        except tp.BadInput as e:
            sys.exit("speed_vs_error_table: %s" % e)


MARKERS = ("s", "o", "^", "v", "D")   # open, one per observable, as the gnuplot picture had
NEAR = 0.16      # decades of cost within which two settings' names would overlap
LABEL_PT = 7.0   # points between stacked names


def figure(rows):
    """|z| of every observable against the cost (steps per simulated second), one open marker per
    observable, each setting's tc/(tc/dt) written under its points (stacked where settings share a
    cost), and the line of 1 SD."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import NullFormatter
    fig = Figure(figsize=(6.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    ax.set_xscale("log")
    top = 1.0
    for i, (key, label, _, _) in enumerate(OBSERVABLES):
        y = [abs(r[key]) for r in rows]
        top = max([top] + [v for v in y if v == v])
        ax.plot([r["cost"] for r in rows], y, linestyle="none", marker=MARKERS[i % len(MARKERS)], markersize=5,
                markerfacecolor="none", markeredgewidth=0.9, color="C%d" % i, label=label)
    ax.axhline(1.0, color="gray", linestyle="--", linewidth=0.8, label="1 SD")
    labels = {}
    for r in rows:
        labels.setdefault(r["cost"], []).append("%g/%d" % (r["tc"], r["ratio"]))
    # Each setting's name under its points, just above the axis; the names of settings with one
    # cost stacked, and a stack moved up past the rows its neighbours (within NEAR decades) use.
    under = ax.get_xaxis_transform()          # x in data, y in axes fractions
    taken = []                                # (log10 cost, row)
    rows_used = 1
    for cost in sorted(labels):
        names, lc = labels[cost], math.log10(cost)
        near = {row for c, row in taken if abs(c - lc) < NEAR}
        base = next(b for b in range(len(taken) + 1) if not near & set(range(b, b + len(names))))
        for k, name in enumerate(reversed(names)):
            row = base + k
            taken.append((lc, row))
            rows_used = max(rows_used, row + 1)
            ax.annotate(name, xy=(cost, 0.015), xycoords=under, xytext=(0, LABEL_PT * row),
                        textcoords="offset points", ha="center", va="bottom", fontsize=6)
    top *= 1.08
    ax.set_ylim(-top * (0.05 + 0.045 * rows_used), top)  # room below 0 for the names
    ax.set_xlim(1.5e4, 7e5)
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.grid(True, color="0.85", linewidth=0.5, linestyle=":")
    ax.set_axisbelow(True)
    ax.set_xlabel("cost: steps per simulated second")
    ax.set_ylabel("|difference from the paper settings| / seed-to-seed SD")
    ax.legend(loc="upper right")
    return fig


if __name__ == "__main__":
    main()
