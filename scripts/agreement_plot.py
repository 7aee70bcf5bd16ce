#!/usr/bin/python3
"""The agreement study in one picture: each settled run's predictions (early and late drift
windows) against the DEM's own asymptotic I, with their errors, the line of equality and the
band of the |dI| criterion, max(0.03, 0.25 |I_inf(DEM)|) (docs/agreement.md).

    /usr/bin/python3 scripts/agreement_plot.py OUT.png [RUNS.csv] [--force]
        (RUNS.csv default docs/data/agreement-runs.csv; OUT may end in .png, .pdf or .svg)

RUNS.csv: written by `tumbler verify agreement --runs DIR --csv RUNS.csv`, one row per run and
window; rows of runs that have not settled, or windows without a prediction, are skipped. Prints
one line per row drawn. Draws with matplotlib through python/tumbler_plot.py (Debian
python3-matplotlib, for /usr/bin/python3), by its rules for outputs: an existing OUT is refused
without --force, and with --force replaced only when this program wrote it (a PNG carrying
Software = tumbler); the figure is written to a temporary file beside OUT and renamed into place."""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_plot as tp  # noqa: E402  (sets matplotlib's Agg backend and the project's style)

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

DEFAULT_TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "data", "agreement-runs.csv")
WINDOWS = (("early", "o", "#c0392b", "early window (2-6 s)"),
           ("late", "s", "#2471a3", "late window (after 3 turns)"))


def settled_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            if r["settled"] == "true" and r["window"] in ("early", "late") and r["pred_I_inf"]:
                yield r


def tolerance(x):
    """The |dI| criterion's band half-width at DEM I = x: max(0.03, 0.25 |x|)."""
    return np.maximum(0.03, 0.25 * np.abs(x))


def figure(rows):
    runs = sorted({r["run"] for r in rows})
    lo = min(min(float(r["dem_I_inf"]), float(r["pred_I_inf"])) for r in rows) - 0.05
    hi = max(max(float(r["dem_I_inf"]), float(r["pred_I_inf"])) for r in rows) + 0.05
    fig = Figure(figsize=(4.6, 4.6), layout="constrained")
    ax = fig.add_subplot()
    x = np.union1d(np.linspace(lo, hi, 400), [v for v in (-0.12, 0.12) if lo < v < hi])  # the band's kinks
    ax.fill_between(x, x - tolerance(x), x + tolerance(x), color="#e8e8e8", linewidth=0, zorder=0,
                    label="|\u0394I| \u2264 max(0.03, 0.25 |I$_\\mathrm{DEM}$|)")
    ax.plot([lo, hi], [lo, hi], color="black", linestyle="--", linewidth=0.8, zorder=1, label="equal")
    for window, marker, colour, label in WINDOWS:
        w = [r for r in rows if r["window"] == window]
        if not w:
            continue
        ax.errorbar([float(r["dem_I_inf"]) for r in w], [float(r["pred_I_inf"]) for r in w],
                    xerr=[float(r["dem_I_err"] or 0) for r in w], yerr=[float(r["pred_I_err"] or 0) for r in w],
                    fmt=marker, markersize=4.5, color=colour, ecolor=colour, elinewidth=0.8, capsize=2,
                    zorder=3, label=label)
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_aspect("equal")
    ax.grid(True, color="0.85", linewidth=0.5, linestyle=":")
    ax.set_axisbelow(True)
    ax.set_xlabel("DEM: asymptotic I (settled test)")
    ax.set_ylabel("reduced model (settings fixed in advance): asymptotic I")
    ax.set_title("%d settled runs: the reduced model against the DEM" % len(runs))
    ax.legend(loc="upper left")
    return fig, len(runs)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="agreement_plot.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("out", metavar="OUT.png", help="the figure (.png, .pdf or .svg)")
    ap.add_argument("table", metavar="RUNS.csv", nargs="?", default=DEFAULT_TABLE,
                    help="table of tumbler verify agreement --csv (default docs/data/agreement-runs.csv)")
    ap.add_argument("--force", action="store_true", help="replace a figure this program wrote")
    args = ap.parse_args(argv)
    fmt = os.path.splitext(args.out)[1].lstrip(".").lower() or "png"
    try:
        if fmt not in tp.FORMATS:
            raise tp.BadInput("%s: the format must be one of %s" % (args.out, ", ".join(tp.FORMATS)))
        if not os.path.isfile(args.table):
            raise tp.BadInput("%s: no such file" % args.table)
        rows = list(settled_rows(args.table))
        if not rows:
            raise tp.BadInput("no settled run in " + args.table)
        replace = tp.claim_output(args.out, fmt, args.force, [args.table])
        fig, _ = figure(rows)
        tp.write_figure(fig, args.out, fmt, replace, title="agreement: predictions against the DEM")
    except (tp.BadInput, OSError, KeyError) as e:
        what = "%s has no column %s" % (args.table, e) if isinstance(e, KeyError) else str(e)
        sys.exit("agreement_plot.py: " + what)
    for r in rows:
        print(f"{r['run']} {r['window']}: DEM {float(r['dem_I_inf']):+.3f}, predicted {float(r['pred_I_inf']):+.3f}, "
              f"agrees {r['agrees']}")


if __name__ == "__main__":
    main()
