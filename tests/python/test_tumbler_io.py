#!/usr/bin/python3
"""python/tumbler_io.py on a small synthetic run file (and on a real one when TUMBLER_RUN_FILE is set).

    /usr/bin/python3 tests/python/test_tumbler_io.py
    TUMBLER_RUN_FILE=out/study/study-smooth-f30-s1.h5 /usr/bin/python3 tests/python/test_tumbler_io.py
Plain script: prints each failure, then "N passed, M failed"; exits 1 on any failure.
"""
import os
import sys
import tempfile
import traceback

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import tumbler_io as tio  # noqa: E402

passed = failed = 0


def check(name, fn):
    global passed, failed
    try:
        fn()
        passed += 1
    except Exception:
        failed += 1
        print("FAIL: %s" % name)
        traceback.print_exc()


def expect_value_error(fn, *words):
    try:
        fn()
    except ValueError as e:
        for w in words:
            assert w in str(e), "%r not in %r" % (w, str(e))
        return
    raise AssertionError("no ValueError")


def write_synthetic(path, complete=1):
    t = np.linspace(0.0, 1.0, 5)
    with h5py.File(path, "w") as f:
        f.attrs["complete"] = np.int64(complete)
        f.attrs["case_toml"] = "[tumbler]\nradius = 0.035\n"
        f.attrs["I_inf"] = 0.25
        f.attrs["pattern"] = "SLS"
        s = f.create_group("series")
        s["time"] = t
        s["segregation_index"] = t * 0.5
        s["angle_of_repose_deg"] = t + 30.0
        s["surface_speed_m_s"] = t * 0.1
        s["wall_work_J"] = t * 2.0
        s["flowing_layer_m"] = t * 0.01
        s["odd_thing"] = t * 3.0
        s["odd_thing"].attrs["units"] = "kg"           # a units attribute wins over the name
        s["labelled_m"] = t
        s["labelled_m"].attrs["units"] = np.bytes_("mm")
        x = np.linspace(-0.03, 0.03, 4)
        for i, time in enumerate((2.0, 4.0)):
            g = f.create_group("profiles/%06d" % i)
            g.attrs["time"] = time
            g["x"] = x
            g["c_small"] = np.full(4, 0.1 * (i + 1))
            g["c_large"] = np.full(4, 1.0 - 0.1 * (i + 1))
        d = f.create_group("drift")
        d["x_m"] = x
        d["mean_dx_small_m"] = x * 0.1
        d["var_dx_small_m2"] = x * x
        d["pass_period_s"] = np.full(4, 1.5)
        d["n_small"] = np.arange(4.0)
        sn = f.create_group("snapshots/000000")
        sn.attrs["time"] = 4.0
        sn.attrs["step"] = np.int64(400)
        for k in ("x", "y", "z", "radius", "vx", "wz"):
            sn[k] = np.arange(3.0)
        sn["species"] = np.array([0, 1, -1], dtype=np.int32)


def test_synthetic(folder):
    path = os.path.join(folder, "run.h5")
    write_synthetic(path)

    def series():
        s = tio.read_series(path)
        assert sorted(s) == sorted(["time", "segregation_index", "angle_of_repose_deg", "surface_speed_m_s",
                                    "wall_work_J", "flowing_layer_m", "odd_thing", "labelled_m"]), sorted(s)
        units = {k: q.unit for k, q in s.items()}
        assert units == {"time": "s", "segregation_index": "", "angle_of_repose_deg": "deg",
                         "surface_speed_m_s": "m/s", "wall_work_J": "J", "flowing_layer_m": "m",
                         "odd_thing": "kg", "labelled_m": "mm"}, units
        assert all(q.values.shape == (5,) for q in s.values())
        np.testing.assert_array_equal(s["segregation_index"].values, np.linspace(0, 1, 5) * 0.5)
        assert isinstance(s["time"], tio.Quantity) and s["time"].values.dtype == np.float64

    def profiles():
        p = tio.read_profiles(path)
        t, x, cs, cl = p                                  # unpacks like a tuple
        np.testing.assert_array_equal(t.values, [2.0, 4.0])
        assert (t.unit, x.unit, cs.unit, cl.unit) == ("s", "m", "", "")
        assert x.values.shape == (4,) and cs.values.shape == (2, 4) and cl.values.shape == (2, 4)
        np.testing.assert_allclose(cs.values[:, 0], [0.1, 0.2])
        np.testing.assert_allclose(cl.values[1], np.full(4, 0.8))

    def drift():
        d = tio.read_drift(path)
        assert {k: q.unit for k, q in d.items()} == {"x_m": "m", "mean_dx_small_m": "m", "var_dx_small_m2": "m^2",
                                                      "pass_period_s": "s", "n_small": ""}
        assert all(q.values.shape == (4,) for q in d.values())
        try:
            tio.read_drift(path, "drift_late")
            raise AssertionError("a missing group read")
        except KeyError:
            pass

    def snapshots():
        (sn,) = tio.read_snapshots(path)
        assert (sn.name, sn.time, sn.step) == ("000000", 4.0, 400)
        assert {k: q.unit for k, q in sn.fields.items()} == {"x": "m", "y": "m", "z": "m", "radius": "m",
                                                            "vx": "m/s", "wz": "rad/s", "species": ""}
        assert sn.fields["species"].values.dtype == np.int32
        assert tio.read_snapshots(path, which=[-1])[0].name == "000000"

    def attrs():
        a = tio.attributes(path)
        assert a["complete"] == 1 and isinstance(a["complete"], int)
        assert a["case_toml"] == "[tumbler]\nradius = 0.035\n" and isinstance(a["case_toml"], str)
        assert a["pattern"] == "SLS" and a["I_inf"] == 0.25 and isinstance(a["I_inf"], float)
        assert tio.groups(path) == ["drift", "profiles", "series", "snapshots"]

    def case_and_snapshot_times():
        assert tio.read_case(path) == {"tumbler": {"radius": 0.035}}
        assert tio.snapshot_times(path) == [("000000", 4.0)]
        bare = os.path.join(folder, "bare.h5")
        with h5py.File(bare, "w") as f:
            f.attrs["complete"] = np.int64(1)
        assert tio.snapshot_times(bare) == []
        try:
            tio.read_case(bare)
            raise AssertionError("a file without case_toml read")
        except KeyError as e:
            assert bare in str(e) and "case_toml" in str(e)

    def partial():
        p0 = os.path.join(folder, "died.h5")
        write_synthetic(p0, complete=0)
        expect_value_error(lambda: tio.read_series(p0), p0, "complete = 0")
        assert tio.read_series(p0, allow_partial=True)["time"].values.shape == (5,)
        p1 = os.path.join(folder, "going.h5.partial")
        write_synthetic(p1, complete=1)
        for reader in (tio.read_series, tio.read_profiles, tio.read_snapshots, tio.read_drift, tio.attributes,
                       tio.read_case, tio.snapshot_times, tio.groups):
            expect_value_error(lambda: reader(p1), p1, ".partial")
        assert tio.read_case(p1, allow_partial=True)["tumbler"]["radius"] == 0.035
        assert tio.snapshot_times(p0, allow_partial=True) == [("000000", 4.0)]
        p2 = os.path.join(folder, "unmarked.h5")
        with h5py.File(p2, "w") as f:
            f["series/time"] = np.zeros(2)
        expect_value_error(lambda: tio.read_series(p2), p2, "no 'complete'")

    def suffix_rule():
        cases = {"tau_s": "s", "end_dx_se_m": "m", "p0_small_count": "", "n_small": "", "x0_m": "m",
                 "max_overlap": "", "surface_speed_m_s": "m/s", "dissipation_J": "J", "species": ""}
        assert {k: tio.unit_of(k) for k in cases} == cases

    for name, fn in (("series", series), ("profiles", profiles), ("drift", drift), ("snapshots", snapshots),
                     ("attributes", attrs), ("case and snapshot times", case_and_snapshot_times),
                     ("partial refused", partial), ("suffix rule", suffix_rule)):
        check("synthetic " + name, fn)


def test_real(path):
    def real():
        present = tio.groups(path)
        s = tio.read_series(path)
        lengths = {k: q.values.shape for k, q in s.items()}
        assert len(set(lengths.values())) == 1 and len(s["time"].values.shape) == 1, lengths
        assert s["time"].unit == "s"
        a = tio.attributes(path)
        assert a["complete"] == 1 and isinstance(a["case_toml"], str) and a["case_toml"]
        msg = ["%s: %d series of %d samples" % (os.path.basename(path), len(s), s["time"].values.size)]
        if "profiles" in present:
            t, x, cs, _ = tio.read_profiles(path)
            assert cs.values.shape == (t.values.size, x.values.size) and np.all(np.diff(t.values) > 0)
            msg.append("%d profiles of %d points" % cs.values.shape)
        if "snapshots" in present:
            snaps = tio.read_snapshots(path)
            assert all(len({q.values.shape for q in sn.fields.values()}) == 1 for sn in snaps)
            msg.append("%d snapshots of %d particles" % (len(snaps), snaps[-1].fields["x"].values.size))
        for g in ("drift", "drift_early", "drift_late", "trajectories", "trajectory_starts"):
            if g in present:
                d = tio.read_table(path, g)
                assert len({q.values.shape for q in d.values()}) == 1, g
                msg.append("%s %d x %d" % (g, len(d), next(iter(d.values())).values.size))
        print("real file: " + ", ".join(msg))

    check("real file " + path, real)


with tempfile.TemporaryDirectory() as tmp:
    test_synthetic(tmp)
if os.environ.get("TUMBLER_RUN_FILE"):
    test_real(os.environ["TUMBLER_RUN_FILE"])
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
