#!/usr/bin/env python3
"""Net axial drift per pass of each species: a test of the scene's mirror symmetry.

    net_drift.py RUN.h5 [--group drift_early] [--allow-partial]   (the run file's x-only tables)
    net_drift.py TABLE.csv                          (a drift CSV as tumbler run writes it)

The tumbler and its rotation are symmetric under x -> -x, so in a bed that is still mixed the
counts-weighted mean of a drift table's mean_dx over all bins must vanish within its error. Prints,
per table and species, that mean and its standard error (from the bins' variances and counts) in
micrometres, and how many standard errors it lies from zero. docs/results.md uses it on the early
window (entries in 2-6 s) of the paper-scale runs.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402


def net(rows, species):
    """(mean, standard error, passes) of the axial displacement per pass over all bins."""
    n = sum(r["n_" + species] for r in rows)
    if n == 0:
        return math.nan, math.nan, 0
    mean = sum(r["n_" + species] * r["mean_dx_%s_m" % species] for r in rows) / n
    # Each pass's displacement has its bin's variance: Var(mean) = sum(n_b var_b) / n².
    se = math.sqrt(sum(r["n_" + species] * r["var_dx_%s_m2" % species] for r in rows)) / n
    return mean, se, n


def tables_of_run(path, group, allow_partial):
    names = [group] if group else [g for g in tio.groups(path, allow_partial)
                                   if g == "drift" or (g.startswith("drift_") and g != "drift_state")]
    out = {}
    for g in names:
        cols = tio.read_drift(path, g, allow_partial)
        rows = len(cols["x_m"].values) if "x_m" in cols else 0
        out[g] = [{k: float(q.values[i]) for k, q in cols.items()} for i in range(rows)]
    return out


def table_of_csv(path):
    with open(path, newline="") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    if rows and "c_large" in rows[0]:
        sys.exit("net_drift: %s is a drift-by-state table; give an x-only one" % path)
    return {path: rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", help="run file (.h5, .h5.partial) or drift CSV")
    ap.add_argument("--group", help="one table of the run file (drift, drift_early, drift_late)")
    ap.add_argument("--allow-partial", action="store_true", help="read a run that is still going (.partial)")
    a = ap.parse_args()
    try:
        tables = table_of_csv(a.source) if a.source.endswith(".csv") else \
            tables_of_run(a.source, a.group, a.allow_partial)
    except (OSError, ValueError, KeyError) as e:
        sys.exit("net_drift: %s" % e)
    for name, rows in tables.items():
        for sp in ("small", "large"):
            m, se, n = net(rows, sp)
            print("%s %s: %+.1f +- %.1f um per pass (%d passes, %.1f SE from zero)"
                  % (name, sp, m * 1e6, se * 1e6, n, abs(m) / se if se > 0 else math.nan))


if __name__ == "__main__":
    main()
