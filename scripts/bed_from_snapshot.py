#!/usr/bin/env python3
"""Write the free particles of one snapshot of a run file as a bed file (`tumbler run --bed`).

    bed_from_snapshot.py RUN.h5 [--time T] --out BED [--force]

The snapshot nearest T (default: the last) keeps its positions, velocities and spins, so a run
from the bed continues a flowing state (for measurements of cost on a realistic bed; it is not a
resume: the wall starts at angle 0, so choose a snapshot at a whole number of turns for a rough
wall). `tumbler run --bed` checks the bed against the case before anything runs.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402

HEADER = "# tumbler bed v1: species radius_m x y z vx vy vz wx wy wz (free particles only)"
COLUMNS = ("species", "radius", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--time", type=float, help="snapshot time [s] (default: the last snapshot)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--force", action="store_true", help="replace an existing bed this script wrote")
    ap.add_argument("--allow-partial", action="store_true", help="read a run that is still going (.partial)")
    a = ap.parse_args()
    if os.path.exists(a.out):
        with open(a.out) as f:
            first = f.readline().rstrip("\n")
        if not a.force:
            sys.exit(f"bed_from_snapshot: {a.out} exists (--force replaces a bed file)")
        if first != HEADER:
            sys.exit(f"bed_from_snapshot: {a.out} is not a bed file; left alone")
    try:
        times = [t for _, t in tio.snapshot_times(a.run, a.allow_partial)]
        if not times:
            sys.exit(f"bed_from_snapshot: {a.run} has no /snapshots")
        k = len(times) - 1 if a.time is None else min(range(len(times)), key=lambda i: abs(times[i] - a.time))
        fields = tio.read_snapshots(a.run, [k], a.allow_partial)[0].fields
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"bed_from_snapshot: {e}")
    cols = [fields[c].values for c in COLUMNS]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as o:
        o.write(HEADER + "\n")
        for row in zip(*cols):
            o.write("%d " % row[0] + " ".join("%.17g" % v for v in row[1:]) + "\n")
    os.replace(tmp, a.out)
    print(f"bed_from_snapshot: {len(cols[0])} particles at t = {times[k]:.6g} s of {a.run} -> {a.out}")


if __name__ == "__main__":
    main()
