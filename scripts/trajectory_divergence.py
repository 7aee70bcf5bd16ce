#!/usr/bin/python3
"""How far two runs from one bed lie apart, snapshot by snapshot, beside another seed's run.

   /usr/bin/python3 scripts/trajectory_divergence.py A.h5 A_AGAIN.h5 B.h5 OTHER.h5 DENSITY

For each snapshot of A: the largest distance between a particle in A and the same particle
(by index) in A_AGAIN (A's binary again: 0 if it is deterministic) and in B, and the kinetic
energy (translation and rotation) and segregation index of A, B and OTHER. Read through
python/tumbler_io.py (h5py: every digit; Debian's python3-h5py is for /usr/bin/python3), as any
file is, finished or not (allow_partial, without HDF5's file lock, as the h5dump calls this
script made before). scripts/fma-divergence.sh runs it.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402

FIELDS = ("index", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "species")


def snapshot(h5, group, density):
    names = [n for n, _ in tio.snapshot_times(h5, allow_partial=True)]
    if group not in names:
        sys.exit("trajectory_divergence.py: %s has no snapshot %s (it has %s)"
                 % (h5, group, ", ".join(names) or "none"))
    (snap,) = tio.read_snapshots(h5, which=[names.index(group)], allow_partial=True)
    missing = [k for k in FIELDS if k not in snap.fields]
    if missing:
        sys.exit("trajectory_divergence.py: %s snapshot %s has no %s" % (h5, group, ", ".join(missing)))
    # Python floats, as the values were when read as text with all digits (h5dump -m %.17g)
    q = {k: snap.fields[k].values.astype(float).tolist() for k in FIELDS}
    order = sorted(range(len(q["index"])), key=lambda i: q["index"][i])
    q = {k: [v[i] for i in order] for k, v in q.items()}
    ke = 0.0
    sx, sv = [0.0, 0.0], [0.0, 0.0]
    for i, r in enumerate(q["radius"]):
        m = density * 4.0 / 3.0 * math.pi * r ** 3
        v2 = q["vx"][i] ** 2 + q["vy"][i] ** 2 + q["vz"][i] ** 2
        w2 = q["wx"][i] ** 2 + q["wy"][i] ** 2 + q["wz"][i] ** 2
        ke += 0.5 * m * v2 + 0.5 * 0.4 * m * r * r * w2
        s = 1 if q["species"][i] == 1 else 0
        sx[s] += abs(q["x"][i]) * r ** 3
        sv[s] += r ** 3
    radius = float(tio.attributes(h5, allow_partial=True)["radius"])
    q["ke"], q["index_I"] = ke, (sx[1] / sv[1] - sx[0] / sv[0]) / radius
    return q


def largest_distance(p, q):
    return max(math.dist((p["x"][i], p["y"][i], p["z"][i]), (q["x"][i], q["y"][i], q["z"][i]))
               for i in range(len(p["x"])))


def main():
    a, again, b, other, density = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
    groups = [name for name, _ in tio.snapshot_times(a, allow_partial=True)]
    print("| snapshot | max \\|Δr\\| A–A again [m] | max \\|Δr\\| A–B [m] | KE A [J] | KE B [J] "
          "| KE other seed [J] | I A | I B | I other seed |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for g in groups:
        qa, qa2, qb, qo = (snapshot(f, g, density) for f in (a, again, b, other))
        print("| %s | %.2g | %.2g | %.6g | %.6g | %.6g | %+.5f | %+.5f | %+.5f |"
              % (g, largest_distance(qa, qa2), largest_distance(qa, qb), qa["ke"], qb["ke"], qo["ke"],
                 qa["index_I"], qb["index_I"], qo["index_I"]))


if __name__ == "__main__":
    main()
