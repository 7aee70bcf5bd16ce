#!/usr/bin/env python3
"""The agreement study in one picture: each run's predictions (early and late drift
windows) against the DEM's own asymptotic I, with their errors, the line of equality and the
study's |dI| <= 0.1 band (docs/agreement.md).

    scripts/agreement_plot.py OUT.png TABLE.md [TABLE.md ...]

TABLE.md: markdown written by `tumbler verify agreement --runs DIR --output TABLE.md` (rows of
runs that have not settled are skipped). A run listed in several tables is drawn once (the last).
Draws with gnuplot (Debian gnuplot-nox), as the run pictures do."""
import os
import re
import subprocess
import sys
import tempfile

NUM = r"(-?[0-9.]+(?:e-?[0-9]+)?)"
CELL = re.compile(r"(SLS|LSL|none|multi-band)\s+" + NUM + r"\s*±\s*" + NUM)


def rows(path):
    for line in open(path, encoding="utf-8"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 8 or not cells[0].startswith("study-"):
            continue
        dem = re.match(NUM + r"\s*±\s*" + NUM + r"\s*\((SLS|LSL|none|multi-band)\)", cells[5])
        early, late = CELL.match(cells[6]), CELL.match(cells[7])
        if not (dem and early and late):
            continue  # not settled, or a window without a prediction
        yield cells[0], float(dem[1]), float(dem[2]), [(float(m[2]), float(m[3])) for m in (early, late)]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, tables = sys.argv[1], sys.argv[2:]
    runs = {}
    for t in tables:
        for name, i_dem, e_dem, pred in rows(t):
            runs[name] = (i_dem, e_dem, pred)
    if not runs:
        sys.exit("agreement_plot.py: no settled run in " + " ".join(tables))
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "runs.dat")
        with open(data, "w") as f:
            for k in (0, 1):  # early, late: gnuplot's index 0 and 1
                for name, (i_dem, e_dem, pred) in sorted(runs.items()):
                    f.write(f"{i_dem} {pred[k][0]} {e_dem} {pred[k][1]} {name}\n")
                f.write("\n\n")
        script = f"""
set terminal pngcairo size 800,700 font ',11'
set output '{out}.tmp.png'
set xlabel 'DEM: asymptotic I (settled test)'
set ylabel 'reduced model (settings fixed in advance): asymptotic I'
set xrange [-0.45:0.05]; set yrange [-0.45:0.05]
set size square; set key top left; set grid
set title '{len(runs)} settled runs: the reduced model against the DEM'
f(x) = x
plot f(x)+0.1 with filledcurves y1=-1 fc rgb '#eeeeee' notitle, \\
     f(x)-0.1 with filledcurves y1=-1 fc rgb '#ffffff' notitle, \\
     f(x) lc rgb 'black' dt 2 title 'equal (band: |ΔI| ≤ 0.1)', \\
     '{data}' index 0 using 1:2:3:4 with xyerrorbars pt 7 ps 1.3 lc rgb '#c0392b' title 'early window (2-6 s)', \\
     '{data}' index 1 using 1:2:3:4 with xyerrorbars pt 5 ps 1.3 lc rgb '#2471a3' title 'late window (after 3 turns)'
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.replace(out + ".tmp.png", out)
    for name, (i_dem, e_dem, pred) in sorted(runs.items()):
        print(f"{name}: DEM {i_dem:+.3f} ± {e_dem:.3f}, early {pred[0][0]:+.3f}, late {pred[1][0]:+.3f}")


if __name__ == "__main__":
    main()
