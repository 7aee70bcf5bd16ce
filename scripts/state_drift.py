#!/usr/bin/env python3
"""Does the drift depend on the local composition? The drift-by-state table against its pooled rows.

    state_drift.py RUN.h5 [--allow-partial]    (the run file's /drift_state)
    state_drift.py RUN_drift_state.csv         (as tumbler run writes it)
    [--min-passes 30]                          (a bin's row counts with this many passes of each species)

For every x row and measured composition bin (the profile's c_large at the pass's entry) it
prints the relative drift v = mean_dx_large/T_large - mean_dx_small/T_small in um/s and its
departure from the pooled drift of all bins at that x, pooled as the model by state pools them
(per species sum(n mean_dx) / sum(n T): each bin's mean_dx/T weighted by w = n T / sum(n T)), with
the departure's standard error (the bin is part of the pool: Var = (1 - w_b)^2 s_b^2 + sum over
the other bins of w_k^2 s_k^2, per species). Then the homogeneity test of independent estimates (docs/reduced-model.md section 13): at every x with k >= 2 measured bins, chi^2_x = sum of (v_b - v_w)^2 / s_b^2
with v_w the inverse-variance mean, k - 1 degrees of freedom; summed over x, and the probability
of a chi^2 that large if the drift did not depend on the composition. A small probability says it
does.
"""
import argparse
import collections
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402

SPECIES = ("small", "large")


def chi2_survival(x, dof):
    """P(chi^2_dof >= x): the regularised upper incomplete gamma Q(dof/2, x/2)."""
    a, z = dof / 2.0, x / 2.0
    if z <= 0:
        return 1.0
    log_front = a * math.log(z) - z - math.lgamma(a)
    if z < a + 1:  # series for P
        term = total = 1.0 / a
        k = a
        while term > 1e-16 * total:
            k += 1
            term *= z / k
            total += term
        return max(0.0, 1.0 - total * math.exp(log_front))
    # continued fraction for Q (Lentz)
    b, c, d = z + 1 - a, 1e300, 1 / (z + 1 - a)
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return math.exp(log_front) * h


def rows_of(source, allow_partial):
    if source.endswith(".csv"):
        with open(source, newline="") as f:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
        if rows and "c_large" not in rows[0]:
            raise ValueError("%s has no c_large column: not a drift-by-state table" % source)
        return rows
    cols = tio.read_drift(source, "drift_state", allow_partial)
    n = len(cols["x_m"].values) if "x_m" in cols else 0
    return [{k: float(q.values[i]) for k, q in cols.items()} for i in range(n)]


def drift_and_variance(r, sp):
    """(mean_dx/T, its variance) of one species in one row."""
    t = r["pass_period_%s_s" % sp]
    return r["mean_dx_%s_m" % sp] / t, r["var_dx_%s_m2" % sp] / r["n_" + sp] / t ** 2


def departures(rows, min_passes):
    """Per x with a measured bin: the pooled v (all bins), the measured bins' (c_large, v,
    departure, SE, n_large) and the homogeneity chi^2 of the measured bins."""
    by_x = collections.defaultdict(list)
    for r in rows:
        by_x[r["x_m"]].append(r)
    out = {}
    for x, everyone in sorted(by_x.items()):
        group = [r for r in everyone if r["n_small"] >= min_passes and r["n_large"] >= min_passes]
        if not group:
            continue
        # Pass-time shares of every bin at x, per species: the pool is sum(n mean) / sum(n T).
        share = {sp: [r["n_" + sp] * r["pass_period_%s_s" % sp] for r in everyone] for sp in SPECIES}
        share = {sp: [w / sum(ws) for w in ws] for sp, ws in share.items()}
        pooled = sum(sign * sum(w * drift_and_variance(r, sp)[0] for w, r in zip(share[sp], everyone))
                     for sp, sign in (("large", 1.0), ("small", -1.0)))
        result = []
        for r in group:
            b = everyone.index(r)
            v = drift_and_variance(r, "large")[0] - drift_and_variance(r, "small")[0]
            var = 0.0
            for sp in SPECIES:
                for k, q in enumerate(everyone):
                    w = share[sp][k]
                    var += ((1 - w) if k == b else w) ** 2 * drift_and_variance(q, sp)[1]
            result.append((r["c_large"], v, v - pooled, math.sqrt(var), int(r["n_large"])))
        # Homogeneity of the bins' v at this x: inverse-variance mean and chi^2 with k - 1 dof.
        chi2 = 0.0
        if len(group) > 1:
            v = [drift_and_variance(r, "large")[0] - drift_and_variance(r, "small")[0] for r in group]
            s2 = [drift_and_variance(r, "large")[1] + drift_and_variance(r, "small")[1] for r in group]
            mean = sum(vi / si for vi, si in zip(v, s2)) / sum(1 / si for si in s2)
            chi2 = sum((vi - mean) ** 2 / si for vi, si in zip(v, s2))
        out[x] = (pooled, result, chi2)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", help="run file (.h5, .h5.partial) or <run>_drift_state.csv")
    ap.add_argument("--min-passes", type=float, default=30.0,
                    help="passes of each species a bin's row needs (default 30, as the model by state)")
    ap.add_argument("--allow-partial", action="store_true", help="read a run that is still going (.partial)")
    a = ap.parse_args()
    if not a.min_passes >= 2:
        sys.exit("state_drift: --min-passes = %g is out of range: must be >= 2" % a.min_passes)
    try:
        rows = rows_of(a.source, a.allow_partial)
    except (OSError, ValueError, KeyError) as e:
        sys.exit("state_drift: %s" % e)
    table = departures(rows, a.min_passes)
    if not table:
        sys.exit("state_drift: %s: no row has %g passes of each species" % (a.source, a.min_passes))
    print("x [mm]  pooled v [um/s]  bins: c_large v departure +- SE (n_large)")
    chi2, dof, beyond = 0.0, 0, 0
    for x, (pooled, result, chi2_x) in table.items():
        cells = "  ".join("%.1f %+7.1f %+7.1f +- %5.1f (%d)" % (c, v * 1e6, d * 1e6, s * 1e6, n)
                          for c, v, d, s, n in result)
        print("%6.1f  %+8.1f  %s" % (x * 1e3, pooled * 1e6, cells))
        if len(result) > 1:
            chi2 += chi2_x
            beyond += sum(abs(d) > 3 * s for _, _, d, s, _ in result)
            dof += len(result) - 1
    if dof == 0:
        print("no x has two measured bins: no test of the composition dependence")
        return
    print("chi^2 = %.1f for %d degrees of freedom (%d departures beyond 3 SE): P(no dependence gives "
          "this or more) = %.2g" % (chi2, dof, beyond, chi2_survival(chi2, dof)))


if __name__ == "__main__":
    main()
