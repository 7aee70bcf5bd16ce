#!/usr/bin/python3
"""python/tumbler_plot.py: the numbers its figures draw, and its rules for output files.

    /usr/bin/python3 tests/python/test_tumbler_plot.py [RUN.h5 [RUN_OTHER_SEED.h5]]

Synthetic run files (h5py, the layout of docs/case-files.md) always; real run files as well: the
ones given (or TUMBLER_RUN_FILE), else two tiny runs (seeds 1 and 2 of
tests/scene/cases/pipeline-smooth.toml cut to 3 s, about 7 s each on one core) made with
TUMBLER_BIN or build/release/app/tumbler; without a binary the real-file tests are skipped, saying
so. Plain script: prints each failure, then "N passed, M failed[, K skipped]"; exits 1 on any failure.
"""
import os
import subprocess
import sys
import tempfile
import traceback

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "python", "tumbler_plot.py")
sys.path.insert(0, os.path.join(ROOT, "python"))
import tumbler_plot as tp  # noqa: E402

passed = failed = skipped = 0


def check(name, fn):
    global passed, failed
    try:
        fn()
        passed += 1
    except Exception:
        failed += 1
        print("FAIL: %s" % name)
        traceback.print_exc()


def plot(*args):
    """Run the program; (exit status, stdout, stderr)."""
    p = subprocess.run([sys.executable, SCRIPT] + [str(a) for a in args], capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def expect_refusal(args, *words):
    rc, out, err = plot(*args)
    assert rc == 2, "exit %d, not 2: %s %s" % (rc, out, err)
    assert "wrote" not in out, out
    for w in words:
        assert w in err, "%r not in the message %r" % (w, err)
    return err


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def has_software_chunk(data):
    """The C++ writers' own test (dem/io/src/outputs.cpp png_by_tumbler), independent of tumbler_plot."""
    return data.startswith(b"\x89PNG\r\n\x1a\n") and b"tEXtSoftware\x00tumbler" in data


def no_temporaries(folder):
    left = [n for n in os.listdir(folder) if n.endswith(".tmp")]
    assert not left, "temporary files left behind: %s" % left


# ---------------------------------------------------------------------------------------------
# A synthetic run file in the run-file layout, with numbers whose figures are known

CASE = """[case]
name = "synthetic"
[tumbler]
radius_m = 0.02
fill = 0.3
rpm = 15.0
wall = "smooth"
mu_wall = 0.7
[particles.small]
d_mm = 2.0
polydispersity = 0.05
volume_share = 0.5
[particles.large]
d_mm = 4.0
polydispersity = 0.05
volume_share = 0.5
[run]
seed = %d
threads = 1
[output]
profile_interval_s = 1.0
"""

SYN_T = np.linspace(0.0, 4.0, 9)                       # series times
SYN_X = np.array([-0.015, -0.005, 0.005, 0.015])       # profile planes [m]
SYN_PARTICLES = {                                      # x, y, z [m], radius [m], species
    "x": [0.001, 0.002, -0.003, 0.004, 0.005, 0.0],
    "y": [0.0005, -0.0015, 0.0030, -0.0025, 0.0019, 0.0],
    "z": [-0.010, -0.012, -0.008, -0.015, -0.009, -0.019],
    "radius": [0.001, 0.002, 0.00105, 0.0019, 0.00095, 0.001],
    "species": [0, 1, 0, 1, 0, -1],
}


def syn_index(seed):
    return -0.05 * SYN_T + 0.01 * seed                 # seeds 1, 2, 4: known mean and SE


def syn_c_large(k):
    c = np.array([0.1, 0.5 + 0.1 * k, 0.6, 0.2 + 0.05 * k])
    if k == 0:
        c[0] = np.nan                                  # outside the bed
    return c


def write_synthetic(path, seed=1, complete=1, groups=("series", "profiles", "snapshots", "drift")):
    def ds(g, name, values, units):
        g[name] = np.asarray(values)
        g[name].attrs["units"] = np.bytes_(units)
        g[name].attrs["description"] = np.bytes_(name)

    with h5py.File(path, "w") as f:
        f.attrs["complete"] = np.int64(complete)
        f.attrs["written_by"] = np.bytes_("tumbler")
        f.attrs["case_toml"] = np.bytes_(CASE % seed)
        f.attrs["radius"] = 0.02
        f.attrs["drift_early_from_s"], f.attrs["drift_early_to_s"] = 2.0, 6.0
        f.attrs["drift_early_passes"] = np.int64(40)
        if "series" in groups:
            s = f.create_group("series")
            ds(s, "time", SYN_T, "s")
            ds(s, "segregation_index", syn_index(seed), "1")
        if "profiles" in groups:
            for k in range(3):
                g = f.create_group("profiles/%06d" % k)
                g.attrs["time"] = float(k + 1)
                ds(g, "x", SYN_X, "m")
                ds(g, "c_large", syn_c_large(k), "1")
                ds(g, "c_small", 1 - syn_c_large(k), "1")
        if "snapshots" in groups:
            for k, time in enumerate((2.0, 4.0)):
                g = f.create_group("snapshots/%06d" % k)
                g.attrs["time"], g.attrs["step"] = time, np.int64(1000 * (k + 1))
                for name in ("x", "y", "z", "radius"):
                    ds(g, name, np.array(SYN_PARTICLES[name]) * (1.0 if k == 1 else 0.9), "m")
                ds(g, "species", np.array(SYN_PARTICLES["species"], dtype=np.int32), "1")
        if "drift" in groups:
            for name, scale in (("drift", 1.0), ("drift_early", 2.0)):
                g = f.create_group(name)
                ds(g, "x_m", SYN_X, "m")
                ds(g, "mean_dx_small_m", scale * np.array([1e-3, 0.5e-3, -0.5e-3, -1e-3]), "m")
                ds(g, "mean_dx_large_m", scale * np.array([-2e-3, -1e-3, 1e-3, 2e-3]), "m")
                ds(g, "var_dx_small_m2", np.array([4e-6, 9e-6, 16e-6, 1e-6]), "m^2")   # SE = sqrt(var / n)
                ds(g, "var_dx_large_m2", np.array([1e-6, 4e-6, 0.0, 25e-6]), "m^2")
                ds(g, "n_small", np.array([4.0, 9.0, 16.0, 100.0]), "1")                # -> 1, 1, 1, 0.1 mm
                ds(g, "n_large", np.array([1.0, 16.0, 5.0, 4.0]), "1")                  # -> 1, 0.5, 0, 2.5 mm


def collection(ax, gid):
    found = [c for c in ax.collections if c.get_gid() == gid]
    assert len(found) == 1, "%d collections with gid %s" % (len(found), gid)
    return found[0]


def test_numbers():
    def band_same_grid():
        t = np.linspace(0, 4, 9)
        grid, mean, se = tp.index_band([t, t, t], [0.1 * t, 0.1 * t + 0.01, 0.1 * t + 0.02])
        np.testing.assert_array_equal(grid, t)
        np.testing.assert_allclose(mean, 0.1 * t + 0.01, rtol=0, atol=1e-15)
        np.testing.assert_allclose(se, np.full(9, 0.01 / np.sqrt(3)), rtol=1e-12)

    def band_by_hand():
        # 1, 2, 4: mean 7/3, sample variance ((4/3)^2 + (1/3)^2 + (5/3)^2) / 2 = 7/3, SE sqrt(7/9)
        grid, mean, se = tp.index_band([[0.0, 1.0]] * 3, [[1.0, 0.0], [2.0, 0.0], [4.0, 0.0]])
        np.testing.assert_allclose([mean[0], se[0]], [7 / 3, np.sqrt(7) / 3], rtol=1e-14)
        assert se[1] == 0.0 and mean[1] == 0.0

    def band_common_grid():
        # A on 1, 2, ..., 10 s; B on 0, 0.5, ..., 12 s; linear I, so interpolation is exact: the grid
        # is A's times (A ends first, B starts before A), the difference 1 gives SE 1/2.
        ta, tb = np.arange(1.0, 11.0), np.arange(0.0, 12.01, 0.5)
        grid, mean, se = tp.index_band([tb, ta], [2 * tb + 1, 2 * ta])
        np.testing.assert_array_equal(grid, ta)
        np.testing.assert_allclose(mean, 2 * ta + 0.5, rtol=1e-14)
        np.testing.assert_allclose(se, np.full(ta.size, 0.5), rtol=1e-12)
        # B ending first, starting later: the grid is B's times inside A's span.
        grid, _, _ = tp.index_band([ta, np.array([2.5, 3.0, 3.5, 20.0])[:3]], [ta, np.zeros(3)])
        np.testing.assert_array_equal(grid, [2.5, 3.0, 3.5])

    def band_refusals():
        for times, values in (([np.arange(3.0)], [np.zeros(3)]),                      # one run
                              ([np.arange(3.0), np.arange(5.0, 8.0)], [np.zeros(3)] * 2),   # no overlap
                              ([np.array([0.0, 2.0, 1.0]), np.arange(3.0)], [np.zeros(3)] * 2)):  # unordered
            try:
                tp.index_band(times, values)
            except ValueError:
                continue
            raise AssertionError("index_band accepted %s" % (times,))

    def drift_se():
        se = tp.drift_standard_error([4.0, 9.0, 0.0, 2.0], [4.0, 9.0, 5.0, 0.0])
        np.testing.assert_allclose(se[:3], [1.0, 1.0, 0.0], rtol=1e-15)
        assert np.isnan(se[3])

    def scale_bar():
        assert [tp.scale_bar_mm(r) for r in (20, 35, 70, 200, 3)] == [5, 10, 20, 50, 1]

    def names():
        class R:
            def __init__(self, stem):
                self.stem = stem

            def case_value(self, *a, **k):
                return "case"
        assert tp.seeds_name([R("study-smooth-f30-s1"), R("study-smooth-f30-s2")]) == "study-smooth-f30"
        assert tp.seeds_name([R("tiny"), R("tiny2")]) == "tiny"
        assert tp.seeds_name([R("a1"), R("b1")]) == "case"

    for name, fn in (("index band, one grid", band_same_grid), ("index band by hand", band_by_hand),
                     ("index band, common grid", band_common_grid), ("index band refusals", band_refusals),
                     ("drift standard error", drift_se), ("scale bar", scale_bar), ("seeds' name", names)):
        check(name, fn)


def test_synthetic_figures(folder):
    runs = {}
    for seed in (1, 2, 4):
        runs[seed] = os.path.join(folder, "syn-s%d.h5" % seed)
        write_synthetic(runs[seed], seed=seed)

    def spacetime():
        run = tp.Run(runs[1], False)
        fig, _ = tp.figure_spacetime(run)
        mesh = collection(fig.axes[0], "c_large")
        expected = np.vstack([syn_c_large(k) for k in range(3)])
        arr = mesh.get_array()
        np.testing.assert_array_equal(np.ma.getdata(arr).reshape(expected.shape), expected)
        np.testing.assert_array_equal(np.ma.getmaskarray(arr).reshape(expected.shape), np.isnan(expected))
        xy = mesh.get_coordinates()                     # (n_t + 1, n_x + 1, 2): t along rows, x across
        assert xy.shape == (4, 5, 2), xy.shape
        np.testing.assert_allclose((xy[0, 1:, 0] + xy[0, :-1, 0]) / 2, SYN_X * 1e3, rtol=1e-12)
        np.testing.assert_allclose((xy[1:, 0, 1] + xy[:-1, 0, 1]) / 2, [1.0, 2.0, 3.0], rtol=1e-12)

    def index_band_drawn():
        fig, note = tp.figure_index([tp.Run(runs[s], False) for s in (1, 2, 4)])
        assert "1 mean band" in note, note
        ax = fig.axes[0]
        (mean_line,) = [ln for ln in ax.lines if ln.get_gid() == "mean0"]
        # seeds 1, 2, 4: I = -0.05 t + 0.01 s; mean offset 7/3 * 0.01, SE sqrt(7)/3 * 0.01
        mean, se = -0.05 * SYN_T + 0.07 / 3, np.full(SYN_T.size, 0.01 * np.sqrt(7) / 3)
        np.testing.assert_allclose(mean_line.get_xdata(), SYN_T)
        np.testing.assert_allclose(mean_line.get_ydata(), mean, rtol=1e-12)
        verts = collection(ax, "band0").get_paths()[0].vertices
        for k, t in enumerate(SYN_T):
            ys = verts[np.isclose(verts[:, 0], t), 1]
            np.testing.assert_allclose([ys.min(), ys.max()], [mean[k] - se[k], mean[k] + se[k]], rtol=1e-12)
        label = ax.yaxis.get_label().get_text()
        assert "SLS" in label and "LSL" in label and label.index("< 0") < label.index("SLS") < label.index("> 0") \
            < label.index("LSL"), label

    def index_other_case_apart():
        other = os.path.join(folder, "syn-other.h5")
        write_synthetic(other, seed=3)
        with h5py.File(other, "a") as f:
            f.attrs["case_toml"] = np.bytes_((CASE % 3).replace("rpm = 15.0", "rpm = 30.0"))
        fig, note = tp.figure_index([tp.Run(runs[1], False), tp.Run(other, False)])
        assert "0 mean band" in note, note          # two cases: no mean across them

    def drift():
        fig, _ = tp.figure_drift(tp.Run(runs[1], False))
        assert len(fig.axes) == 2, "one panel per drift table: %d" % len(fig.axes)
        for ax, scale in zip(fig.axes, (1.0, 2.0)):
            bars = {c.get_label(): c for c in ax.containers}
            for label, mean, se in (("small d = 2 mm", [1.0, 0.5, -0.5, -1.0], [1.0, 1.0, 1.0, 0.1]),
                                    ("large d = 4 mm", [-2.0, -1.0, 1.0, 2.0], [1.0, 0.5, 0.0, 2.5])):
                c = bars[label]
                np.testing.assert_allclose(c.lines[0].get_ydata(), scale * np.array(mean), rtol=1e-12)
                seg = np.array(c.lines[2][0].get_segments())     # one vertical bar per bin
                np.testing.assert_allclose(seg[:, 0, 0], SYN_X * 1e3, rtol=1e-12)
                np.testing.assert_allclose((seg[:, 1, 1] - seg[:, 0, 1]) / 2, se, rtol=1e-12, atol=1e-15)

    def surface_and_section():
        run = tp.Run(runs[1], False)
        p = SYN_PARTICLES
        for view, keep, vertical, order_key in (
                ("surface", [i for i in range(6) if p["species"][i] >= 0], "y", lambda i: p["z"][i]),
                ("section", [i for i in range(6) if abs(p["y"][i]) <= 0.002], "z", lambda i: -abs(p["y"][i]))):
            fig, note = tp.figure_particles(run, 1, view)
            discs = collection(fig.axes[0], "particles")
            order = sorted(keep, key=order_key)
            np.testing.assert_allclose(discs.get_offsets(), [[p["x"][i] * 1e3, p[vertical][i] * 1e3] for i in order],
                                       rtol=1e-12)
            widths = discs.get_widths() if hasattr(discs, "get_widths") else 2 * discs._widths
            np.testing.assert_allclose(widths, [2e3 * p["radius"][i] for i in order], rtol=1e-12)
            want = [tp.SMALL if p["species"][i] == 0 else tp.LARGE if p["species"][i] == 1 else tp.WALL for i in order]
            np.testing.assert_allclose(discs.get_facecolor()[:, :3], want)
            legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
            assert legend[:2] == ["small d = 2 mm", "large d = 4 mm"], legend
            assert "t = 4.00 s" in fig._suptitle.get_text(), fig._suptitle.get_text()
            assert fig.axes[0].get_aspect() == 1.0
        # the section keeps the wall particle at y = 0 (grey), the surface omits it
        assert tp.section_selection(np.array([-2.0, 2.0, 2.01]), 2.0).tolist() == [True, True, False]

    def snapshot_choice():
        run = tp.Run(runs[1], False)
        assert tp.pick_snapshot(run) == 1 and tp.pick_snapshot(run, snapshot=0) == 0
        assert tp.pick_snapshot(run, snapshot=-2) == 0 and tp.pick_snapshot(run, time=2.4) == 0
        try:
            tp.pick_snapshot(run, snapshot=2)
            raise AssertionError("snapshot 2 of 2 accepted")
        except tp.BadInput as e:
            assert runs[1] in str(e) and "2 snapshots" in str(e)

    for name, fn in (("spacetime array is /profiles c_large", spacetime), ("index band drawn", index_band_drawn),
                     ("index: other case not averaged", index_other_case_apart), ("drift error bars", drift),
                     ("surface and section discs", surface_and_section), ("snapshot choice", snapshot_choice)):
        check("synthetic " + name, fn)
    return runs


def test_cli_rules(folder, runs):
    """Command-line rules on synthetic files (fast; no binary needed)."""
    run = runs[1]

    def bad_input():
        expect_refusal([run, "--what", "surface,spectrum", "--out-dir", folder], "spectrum", "surface, section")
        bare = os.path.join(folder, "bare.h5")
        write_synthetic(bare, groups=("series", "snapshots"))
        expect_refusal([bare, "--what", "spacetime", "--out-dir", folder], bare, "/profiles")
        expect_refusal([bare, "--what", "drift", "--out-dir", folder], bare, "/drift")
        expect_refusal([os.path.join(folder, "absent.h5")], "absent.h5", "no such file")
        expect_refusal([run, run], "same file")
        expect_refusal([run, "--what", "surface", "--snapshot", "7", "--out-dir", folder], run, "2 snapshots")
        # default --what: only what the file has, saying what it leaves out
        out = os.path.join(folder, "bare-out")
        rc, stdout, err = plot(bare, "--out-dir", out)
        assert rc == 0 and sorted(os.listdir(out)) == ["bare_index.png", "bare_section.png", "bare_surface.png"], \
            (rc, stdout, err, os.listdir(out))
        assert "no spacetime figure" in err and "no drift figure" in err, err

    def partial():
        died = os.path.join(folder, "died.h5")
        write_synthetic(died, complete=0)
        expect_refusal([died, "--out-dir", folder], died, "complete = 0", "--allow-partial")
        going = os.path.join(folder, "going.h5.partial")
        write_synthetic(going)
        expect_refusal([going, "--out-dir", folder], going, ".partial", "--allow-partial")
        out = os.path.join(folder, "partial-out")
        rc, stdout, err = plot(going, "--allow-partial", "--what", "index,spacetime", "--out-dir", out)
        assert rc == 0, err
        assert sorted(os.listdir(out)) == ["going_index.png", "going_spacetime.png"], os.listdir(out)

    def refusal_before_any_work():
        out = os.path.join(folder, "claim")
        os.makedirs(out)
        foreign = os.path.join(out, "syn-s1_spacetime.png")
        tp.Figure().savefig(foreign, format="png")          # matplotlib's own mark, not tumbler's
        before = read_bytes(foreign)
        expect_refusal([run, "--what", "index,spacetime", "--out-dir", out, "--force"], foreign,
                       "not written by tumbler")
        assert os.listdir(out) == ["syn-s1_spacetime.png"], os.listdir(out)    # no index figure drawn first
        assert read_bytes(foreign) == before
        # a folder where a figure goes, and a file where the folder goes
        os.makedirs(os.path.join(out, "syn-s1_index.png"))
        expect_refusal([run, "--what", "index", "--out-dir", out, "--force"], "is a folder")
        blocker = os.path.join(folder, "blocker")
        open(blocker, "w").close()
        expect_refusal([run, "--what", "index", "--out-dir", os.path.join(blocker, "x")], "blocker")

    def pdf_and_svg_marks():
        out = os.path.join(folder, "vector", "nested")          # missing folders are created
        for fmt in ("pdf", "svg"):
            rc, stdout, err = plot(run, "--what", "index", "--format", fmt, "--out-dir", out)
            path = os.path.join(out, "syn-s1_index." + fmt)
            assert rc == 0 and stdout.strip() == "tumbler_plot: wrote %s (index: 1 run(s), 0 mean band(s))" % path, \
                (stdout, err)
            assert tp.written_by_this_program(path, fmt)
            assert not tp.written_by_this_program(path, "png")
            before = read_bytes(path)
            expect_refusal([run, "--what", "index", "--format", fmt, "--out-dir", out], path, "exists", "--force")
            assert read_bytes(path) == before
            rc, _, err = plot(run, "--what", "index", "--format", fmt, "--out-dir", out, "--force")
            assert rc == 0, err
            foreign = os.path.join(out, "foreign." + fmt)
            tp.Figure().savefig(foreign, format=fmt)           # matplotlib's Creator, not tumbler's
            assert not tp.written_by_this_program(foreign, fmt)
            os.replace(foreign, path)
            before = read_bytes(path)
            expect_refusal([run, "--what", "index", "--format", fmt, "--out-dir", out, "--force"], path,
                           "not written by tumbler")
            assert read_bytes(path) == before
        no_temporaries(out)

    def damaged_own_png():
        out = os.path.join(folder, "cut")
        rc, _, err = plot(run, "--what", "index", "--out-dir", out)
        assert rc == 0, err
        path = os.path.join(out, "syn-s1_index.png")
        data = read_bytes(path)
        assert tp.png_text_chunks(data) is not None and ("Software", "tumbler") in tp.png_text_chunks(data)
        with open(path, "wb") as f:
            f.write(data[:len(data) // 2])                   # a half-written figure is nobody's
        expect_refusal([run, "--what", "index", "--out-dir", out, "--force"], "not written by tumbler")

    for name, fn in (("bad input, exit 2", bad_input), ("partial files", partial),
                     ("all outputs claimed before any is drawn", refusal_before_any_work),
                     ("PDF and SVG marks", pdf_and_svg_marks), ("damaged own PNG", damaged_own_png)):
        check("cli " + name, fn)


# ---------------------------------------------------------------------------------------------
# Real run files

def make_real_runs(folder):
    binary = os.environ.get("TUMBLER_BIN") or os.path.join(ROOT, "build", "release", "app", "tumbler")
    if not os.access(binary, os.X_OK):
        return None, "no tumbler binary (%s; set TUMBLER_BIN or give RUN.h5)" % binary
    case = os.path.join(ROOT, "tests", "scene", "cases", "pipeline-smooth.toml")
    out = []
    for seed in (1, 2):
        path = os.path.join(folder, "tiny-s%d.h5" % seed)
        cmd = [binary, "run", case, "--out", path, "--quiet", "--no-pictures", "--set", "run.seed=%d" % seed,
               "--set", "run.duration_s=3", "--set", "run.settle_s=0.3", "--set", "output.snapshot_interval_s=1.5",
               "--set", "output.profile_interval_s=0.25"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr))
        out.append(path)
    return out, None


def test_real(folder, files):
    run = files[0]
    stem = os.path.basename(run)[:-3]
    out = os.path.join(folder, "figures")

    def every_figure():
        rc, stdout, err = plot(*files, "--out-dir", out)
        assert rc == 0, err
        lines = stdout.strip().splitlines()
        want = ["%s_%s.png" % (stem, w) for w in ("surface", "section", "index", "drift", "spacetime")]
        for name in want:
            path = os.path.join(out, name)
            assert os.path.isfile(path), "%s not written (%s)" % (name, stdout)
            data = read_bytes(path)
            assert has_software_chunk(data), "%s lacks tEXt Software = tumbler" % name
            assert tp.png_text_chunks(data) is not None, "%s is not a whole PNG" % name
            assert sum(path in ln for ln in lines) == 1, "no single line for %s in %s" % (name, stdout)
        assert len(lines) == len(os.listdir(out)), (lines, os.listdir(out))
        assert all(ln.startswith("tumbler_plot: wrote ") for ln in lines), lines
        if len(files) > 1:
            assert "index: %d run(s), 1 mean band(s)" % len(files) in stdout, stdout
        no_temporaries(out)

    def no_overwrite_without_force():
        path = os.path.join(out, stem + "_surface.png")
        before, st = read_bytes(path), os.stat(path)
        expect_refusal([run, "--out-dir", out], path, "exists", "--force")
        assert read_bytes(path) == before and os.stat(path).st_mtime_ns == st.st_mtime_ns
        assert os.stat(path).st_ino == st.st_ino
        no_temporaries(out)

    def force_replaces_own():
        path = os.path.join(out, stem + "_spacetime.png")
        ino = os.stat(path).st_ino
        rc, stdout, err = plot(run, "--what", "spacetime", "--out-dir", out, "--force")
        assert rc == 0 and path in stdout, err
        assert os.stat(path).st_ino != ino, "not replaced by a rename"
        assert has_software_chunk(read_bytes(path))
        no_temporaries(out)

    def force_refuses_foreign():
        path = os.path.join(out, stem + "_drift.png")
        fig = tp.Figure()
        fig.add_subplot().plot([0, 1])
        fig.savefig(path, format="png")                     # matplotlib's Software chunk, not tumbler's
        before = read_bytes(path)
        assert not has_software_chunk(before)
        expect_refusal([run, "--what", "drift", "--out-dir", out, "--force"], path, "not written by tumbler")
        assert read_bytes(path) == before
        with open(path, "wb") as f:                          # not a PNG at all
            f.write(b"notes\n")
        expect_refusal([run, "--what", "drift", "--out-dir", out, "--force"], path, "not written by tumbler")
        assert read_bytes(path) == b"notes\n"
        no_temporaries(out)

    def spacetime_is_profiles():
        with h5py.File(run, "r") as f:                       # straight from the file, not tumbler_io
            names = sorted(f["profiles"])
            c = np.vstack([f["profiles"][n]["c_large"][()] for n in names])
            x = f["profiles"][names[0]]["x"][()]
            t = np.array([f["profiles"][n].attrs["time"] for n in names])
        fig, _ = tp.figure_spacetime(tp.Run(run, False))
        mesh = collection(fig.axes[0], "c_large")
        arr = mesh.get_array()
        np.testing.assert_array_equal(np.ma.getdata(arr).reshape(c.shape), c)      # exactly, NaN included
        np.testing.assert_array_equal(np.ma.getmaskarray(arr).reshape(c.shape), np.isnan(c))
        xy = mesh.get_coordinates()
        np.testing.assert_allclose((xy[0, 1:, 0] + xy[0, :-1, 0]) / 2, x * 1e3, rtol=1e-9)
        np.testing.assert_allclose((xy[1:, 0, 1] + xy[:-1, 0, 1]) / 2, t, rtol=1e-9)
        st, sx, sc = tp.spacetime_array(run)
        np.testing.assert_array_equal(sc, c)
        print("real file: spacetime %d x %d, c_large in [%.3f, %.3f], %d NaN outside the bed"
              % (c.shape + (np.nanmin(c), np.nanmax(c), np.isnan(c).sum())))

    def drift_matches_file_se():
        with h5py.File(run, "r") as f:
            tables = sorted(g for g in f if g == "drift" or (g.startswith("drift_") and g != "drift_state"))
            se = {g: {sp: f[g]["se_dx_%s_m" % sp][()] * 1e3 for sp in ("small", "large")} for g in tables}
        fig, _ = tp.figure_drift(tp.Run(run, False))
        assert [ax.get_title().split(":")[0] for ax in fig.axes][0] == "all passes"
        assert len(fig.axes) == len(tables), (len(fig.axes), tables)
        worst = 0.0
        for ax, g in zip(fig.axes, tables):
            for c in ax.containers:
                sp = c.get_label().split()[0]
                seg = np.array(c.lines[2][0].get_segments()) if len(se[g][sp]) else np.zeros((0, 2, 2))
                half = (seg[:, 1, 1] - seg[:, 0, 1]) / 2
                np.testing.assert_allclose(half, se[g][sp], rtol=1e-9, atol=1e-12)   # the run's own se_dx
                worst = max([worst] + list(np.abs(half - se[g][sp])))
        print("real file: drift error bars = the file's se_dx_* in %s (largest difference %.2g mm)"
              % (", ".join(tables), worst))

    def band_of_real_seeds():
        if len(files) < 2:
            return
        series = []
        for p in files:
            with h5py.File(p, "r") as f:
                series.append((f["series/time"][()], f["series/segregation_index"][()]))
        fig, _ = tp.figure_index([tp.Run(p, False) for p in files])
        (line,) = [ln for ln in fig.axes[0].lines if ln.get_gid() == "mean0"]
        # by hand: the grid is the times of the run that ends first (within the others' span);
        # the others there by linear interpolation (exact where the sampling is shared)
        first = min(range(len(series)), key=lambda k: series[k][0][-1])
        lo = max(t[0] for t, _ in series)
        t0 = series[first][0][series[first][0] >= lo]
        stack = np.vstack([np.interp(t0, t, i) for t, i in series])
        mean = stack.mean(axis=0)
        se = np.sqrt(((stack - mean) ** 2).sum(axis=0) / (len(files) - 1) / len(files))
        np.testing.assert_allclose(line.get_xdata(), t0, rtol=0, atol=0)
        np.testing.assert_allclose(line.get_ydata(), mean, rtol=1e-12, atol=1e-15)
        verts = collection(fig.axes[0], "band0").get_paths()[0].vertices
        for k in (0, t0.size // 2, t0.size - 1):
            ys = verts[np.isclose(verts[:, 0], t0[k], rtol=1e-13, atol=0), 1]
            np.testing.assert_allclose([ys.min(), ys.max()], [mean[k] - se[k], mean[k] + se[k]], rtol=1e-12)
        print("real file: I band over %d seeds on %d times, at t = %g s: %.5f +- %.5f"
              % (len(files), t0.size, t0[k], mean[k], se[k]))

    for name, fn in (("every figure written and marked", every_figure),
                     ("no overwrite without --force", no_overwrite_without_force),
                     ("--force replaces its own", force_replaces_own),
                     ("--force refuses a foreign PNG", force_refuses_foreign),
                     ("spacetime array is /profiles c_large", spacetime_is_profiles),
                     ("drift error bars are the file's SE", drift_matches_file_se),
                     ("index band of real seeds", band_of_real_seeds)):
        check("real " + name, fn)


with tempfile.TemporaryDirectory() as tmp:
    test_numbers()
    syn = test_synthetic_figures(tmp)
    test_cli_rules(tmp, syn)
    given = sys.argv[1:] or ([os.environ["TUMBLER_RUN_FILE"]] if os.environ.get("TUMBLER_RUN_FILE") else [])
    why = None
    if not given:
        try:
            given, why = make_real_runs(tmp)
        except Exception:
            failed += 1
            print("FAIL: making the tiny real runs")
            traceback.print_exc()
    if given:
        test_real(tmp, given)
    elif why:
        skipped += 1
        print("SKIP: real run files: %s" % why)
print("%d passed, %d failed%s" % (passed, failed, ", %d skipped" % skipped if skipped else ""))
sys.exit(1 if failed else 0)
