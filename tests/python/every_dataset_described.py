#!/usr/bin/python3
"""Every dataset of a real run file carries a non-empty `units` and `description` attribute
(the run file's vocabulary, dem/io/src/run_file_vocabulary.cpp).

    /usr/bin/python3 tests/python/every_dataset_described.py RUN.h5
Prints each dataset that lacks them and exits 1; otherwise the count of datasets checked.
"""
import sys

import h5py

missing, seen = [], 0


def visit(name, obj):
    global seen
    if not isinstance(obj, h5py.Dataset):
        return
    seen += 1
    for attr in ("units", "description"):
        value = obj.attrs.get(attr)
        if isinstance(value, bytes):
            value = value.decode("utf-8")
        if not value:
            missing.append("/%s: no %s" % (name, attr))


with h5py.File(sys.argv[1], "r") as f:
    f.visititems(visit)
for m in missing:
    print("FAIL:", m)
if seen == 0:
    print("FAIL: no datasets in", sys.argv[1])
    sys.exit(1)
print("%d datasets, %d without units or description" % (seen, len(missing)))
sys.exit(1 if missing else 0)
