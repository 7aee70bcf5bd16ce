#!/usr/bin/python3
"""A real HDF5 file of ours explains itself (docs/case-files.md, "HDF5 layout"):

- every dataset carries a non-empty `units` and `description` (h5/src/vocabulary.cpp);
- every string attribute is variable-length UTF-8;
- a DEM run file (`--run`) has every group its summary names, empty with a count when there is
  nothing (/drift, /drift_early, /drift_late, /drift_state with `passes`; /trajectories, /trajectory_starts
  with `started`), a snapshot and a profile at t = 0 and at the end of its series;
- a reduced-model prediction (`--prediction`) uses the run file's names for the same things
  (/series/time, /series/segregation_index, /profiles/NNNNNN/{x, c_small, c_large}) with the
  same units, from t = 0 to its final state.

    /usr/bin/python3 tests/python/every_dataset_described.py --run RUN.h5 [--prediction P.h5]
Prints each fault and exits 1; otherwise what it checked.
"""
import argparse
import sys

import h5py

faults = []


def fault(text):
    faults.append(text)


def text(value):
    return value.decode("utf-8") if isinstance(value, bytes) else value


def check_described(f, path):
    units = {}

    def visit(name, obj):
        for attr in obj.attrs:
            t = obj.attrs.get_id(attr).get_type()
            if isinstance(t, h5py.h5t.TypeStringID):
                if not t.is_variable_str() or t.get_cset() != h5py.h5t.CSET_UTF8:
                    fault("%s:/%s attribute %s is not a variable-length UTF-8 string" % (path, name, attr))
        if not isinstance(obj, h5py.Dataset):
            return
        for attr in ("units", "description"):
            if not text(obj.attrs.get(attr)):
                fault("%s:/%s: no %s" % (path, name, attr))
        units[name] = text(obj.attrs.get("units"))

    for attr in f.attrs:  # the root's attributes (visititems skips the root)
        t = f.attrs.get_id(attr).get_type()
        if isinstance(t, h5py.h5t.TypeStringID) and not t.is_variable_str():
            fault("%s: root attribute %s is not a variable-length string" % (path, attr))
    f.visititems(visit)
    return units


def profile_times(f):
    return sorted(float(g.attrs["time"]) for g in f["profiles"].values())


def check_run(path):
    with h5py.File(path, "r") as f:
        units = check_described(f, path)
        for group, count in (("drift", "passes"), ("drift_early", "passes"), ("drift_late", "passes"), ("drift_state", "passes"),
                             ("trajectories", "started"), ("trajectory_starts", "started")):
            if group not in f:
                fault("%s: no /%s (an empty group with %s = 0 is expected when there is nothing)" % (path, group, count))
            elif count not in f[group].attrs:
                fault("%s: /%s has no attribute %s" % (path, group, count))
        t_end = float(f["series/time"][-1])
        snaps = sorted(float(g.attrs["time"]) for g in f["snapshots"].values())
        for what, times in (("snapshot", snaps), ("profile", profile_times(f))):
            if not times or times[0] != 0.0:
                fault("%s: no %s at t = 0 (first at %s)" % (path, what, times[:1]))
            if not times or times[-1] != t_end:
                fault("%s: no %s of the final state at t = %g (last at %s)" % (path, what, t_end, times[-1:]))
        return units


def check_prediction(path, run_units):
    with h5py.File(path, "r") as f:
        units = check_described(f, path)
        for name in ("series/time", "series/segregation_index"):
            if name not in f:
                fault("%s: no /%s (the run files' name)" % (path, name))
        times = profile_times(f)
        if not times or times[0] != 0.0 or times[-1] != float(f.attrs.get("t_end_s", f["series/time"][-1])):
            fault("%s: the profiles do not run from t = 0 to the final state (%s)" % (path, times[:1] + times[-1:]))
        shared = 0
        for name, unit in units.items():
            key = "/".join(p for p in name.split("/") if not p.isdigit())
            for rname, runit in run_units.items():
                if "/".join(p for p in rname.split("/") if not p.isdigit()) == key:
                    shared += 1
                    if unit != runit:
                        fault("%s:/%s has units %s, the run file's %s has %s" % (path, name, unit, rname, runit))
                    break
        return shared


parser = argparse.ArgumentParser()
parser.add_argument("--run", required=True)
parser.add_argument("--prediction")
a = parser.parse_args()
run_units = check_run(a.run)
shared = check_prediction(a.prediction, run_units) if a.prediction else 0
for m in faults:
    print("FAIL:", m)
if not run_units:
    print("FAIL: no datasets in", a.run)
    sys.exit(1)
print("%d datasets in the run file%s, %d faults" % (
    len(run_units), ", %d prediction datasets named and united as in the run file" % shared if a.prediction else "", len(faults)))
sys.exit(1 if faults else 0)
