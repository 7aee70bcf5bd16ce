#!/usr/bin/env python3
"""The agreement study in one picture: each settled run's predictions (early and late drift
windows) against the DEM's own asymptotic I, with their errors, the line of equality and the
band of the |dI| criterion, max(0.03, 0.25 |I_inf(DEM)|) (docs/agreement.md).

    scripts/agreement_plot.py OUT.png [RUNS.csv]   (default docs/data/agreement-runs.csv)

RUNS.csv: written by `tumbler verify agreement --runs DIR --csv RUNS.csv`, one row per run and
window; rows of runs that have not settled, or windows without a prediction, are skipped.
Draws with gnuplot (Debian gnuplot-nox), as the run pictures do."""
import csv
import os
import subprocess
import sys
import tempfile


def settled_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            if r["settled"] == "true" and r["window"] in ("early", "late") and r["pred_I_inf"]:
                yield r


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out = sys.argv[1]
    table = sys.argv[2] if len(sys.argv) == 3 else os.path.join(os.path.dirname(__file__), "..", "docs", "data",
                                                                 "agreement-runs.csv")
    rows = list(settled_rows(table))
    if not rows:
        sys.exit("agreement_plot.py: no settled run in " + table)
    runs = sorted({r["run"] for r in rows})
    lo = min(min(float(r["dem_I_inf"]), float(r["pred_I_inf"])) for r in rows) - 0.05
    hi = max(max(float(r["dem_I_inf"]), float(r["pred_I_inf"])) for r in rows) + 0.05
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "runs.dat")
        with open(data, "w") as f:
            for window in ("early", "late"):  # gnuplot's index 0 and 1
                for r in rows:
                    if r["window"] == window:
                        f.write(f"{r['dem_I_inf']} {r['pred_I_inf']} {r['dem_I_err'] or 0} {r['pred_I_err'] or 0}\n")
                f.write("\n\n")
        script = f"""
set terminal pngcairo size 800,700 font ',11'
set output '{out}.tmp.png'
set xlabel 'DEM: asymptotic I (settled test)'
set ylabel 'reduced model (settings fixed in advance): asymptotic I'
set xrange [{lo}:{hi}]; set yrange [{lo}:{hi}]
set size square; set key top left; set grid
set title '{len(runs)} settled runs: the reduced model against the DEM'
tol(x) = (0.25 * abs(x) > 0.03 ? 0.25 * abs(x) : 0.03)
set samples 400
plot '+' using 1:($1 - tol($1)):($1 + tol($1)) with filledcurves fc rgb '#e8e8e8' title '|ΔI| ≤ max(0.03, 0.25 |I_{{DEM}}|)', \\
     x lc rgb 'black' dt 2 title 'equal', \\
     '{data}' index 0 using 1:2:3:4 with xyerrorbars pt 7 ps 1.3 lc rgb '#c0392b' title 'early window (2-6 s)', \\
     '{data}' index 1 using 1:2:3:4 with xyerrorbars pt 5 ps 1.3 lc rgb '#2471a3' title 'late window (after 3 turns)'
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.replace(out + ".tmp.png", out)
    for r in rows:
        print(f"{r['run']} {r['window']}: DEM {float(r['dem_I_inf']):+.3f}, predicted {float(r['pred_I_inf']):+.3f}, "
              f"agrees {r['agrees']}")


if __name__ == "__main__":
    main()
