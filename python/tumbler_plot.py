#!/usr/bin/python3
"""Paper-quality figures of tumbler run files (docs/case-files.md, "Run output"), with matplotlib.

    /usr/bin/python3 python/tumbler_plot.py RUN.h5 [RUN.h5 ...] [--what LIST] [--out-dir DIR]
        [--format png|pdf|svg] [--snapshot N | --time T] [--force] [--allow-partial]

Figures (--what, comma-separated; default: every one the files have the data for):
  surface    the last snapshot (or --snapshot N, --time T: the nearest) seen along gravity (looking
             down -z): x (the rotation axis) to the right, y up, particles painted in order of
             increasing z so the topmost show, as discs of their true radii in mm; wall particles
             omitted; the tumbler's outline (radius R), a scale bar, the species' diameters (from
             the run's case) in the legend, the simulated rotation time in the title.
  section    the same snapshot's particles within one large radius (d_large / 2 of the case) of the
             plane y = 0, seen along +y: x to the right, z up, discs of their true radii, those
             nearest the plane on top; wall particles grey.
  index      I(t) (/series segregation_index) of every file given; two or more runs of one case
             (seeds; the keys `tumbler combine` lets differ may differ) also get their mean and a
             band of +- one standard error across seeds on a common time grid (index_band).
             Negative I is SLS (small at the poles), positive LSL (paper eq. 1; docs/results.md).
  drift      per-pass axial drift of small and large particles against the entry x, with error bars
             of one standard error sqrt(var / n) from the table's variance and count columns, one
             panel per drift table present (/drift, /drift_early, /drift_late, ...).
  spacetime  c_large(x, t) from /profiles, x across and t up, with a colour bar.

Outputs: DIR/<run stem>_<what>.<format> (DIR: --out-dir, else the run file's folder; the stem of
RUN.h5 and RUN.h5.partial is RUN); `index` over several files: <first stem>_index.<format>. The
rules of the project's writers (dem/io/src/outputs.cpp, docs/reliability.md):
  - an existing output is never replaced without --force; with --force only a file this program
    wrote: a PNG carrying the tEXt chunk Software = tumbler, a PDF whose Info dictionary has
    /Creator (tumbler), an SVG whose metadata names the creator tumbler (every figure written here
    carries its format's mark); a folder, another program's file or an input is never replaced;
  - every output is checked before any figure is drawn, so a refusal costs nothing and leaves
    everything as it was; a missing output folder is created;
  - a figure is written to a temporary file in its folder and renamed into place when complete.
Prints one line per figure written. Exit status 0; 2 for bad input (a missing file or group, a
partial run without --allow-partial, an unknown --what, ...) or a refused output, naming the file.

Reads the run files only through tumbler_io.py (next to this file). Importing this module sets
matplotlib's Agg backend and the figures' style (STYLE).
"""
import argparse
import errno
import json
import os
import re
import struct
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tumbler_io as tio  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar  # noqa: E402

WHATS = ("surface", "section", "index", "drift", "spacetime")
FORMATS = ("png", "pdf", "svg")
PROGRAM = "tumbler"   # the mark every figure carries (PNG Software, PDF/SVG Creator)

# The project's picture colours (docs/case-files.md, "Pictures").
SMALL = (40 / 255, 90 / 255, 220 / 255)
LARGE = (220 / 255, 50 / 255, 40 / 255)
WALL = (150 / 255, 150 / 255, 150 / 255)

STYLE = {
    "font.size": 9, "axes.labelsize": 9, "axes.titlesize": 9, "legend.fontsize": 8,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "savefig.dpi": 300, "pdf.fonttype": 42, "svg.fonttype": "path", "svg.hashsalt": PROGRAM,
    "legend.frameon": False,
}
matplotlib.rcParams.update(STYLE)

# Case keys that may differ between the seeds of one scene (dem/tumbler/src/combine.cpp kMayDiffer,
# and run.seed): runs that differ in nothing else are one case for the index band.
MAY_DIFFER = ("case.name", "run.seed", "run.threads", "contact.skin_mm", "contact.resort_every",
              "output.checkpoint_wall_s", "output.pictures", "output.energy_budget",
              "output.upstream_trajectories")

NO_PATTERN = 0.05   # |I| at most this is "no pattern" (docs/results.md)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class BadInput(Exception):
    """A run file, an option or an output that cannot be used: exit status 2, with the message."""


# ---------------------------------------------------------------------------------------------
# Reading (through tumbler_io only)

class Run:
    """One run file: its path, stem, top-level groups, root attributes and parsed case."""

    def __init__(self, path, allow_partial):
        self.path = path
        if not os.path.exists(path):
            raise BadInput("%s: no such file" % path)
        if not os.path.isfile(path):
            raise BadInput("%s: not a regular file" % path)
        self.allow_partial = allow_partial
        try:
            self.groups = tio.groups(path, allow_partial)
            self.attrs = tio.attributes(path, allow_partial)
            self.case = tio.read_case(path, allow_partial)
        except ValueError as e:
            raise BadInput(str(e).replace("pass allow_partial=True", "pass --allow-partial")) from None
        except KeyError as e:
            raise BadInput(e.args[0] if e.args else "%s: not a tumbler run file" % path) from None
        except OSError as e:
            raise BadInput("%s: cannot be read as an HDF5 file (%s)" % (path, e)) from None
        self.partial = path.endswith(".partial") or self.attrs.get("complete") != 1
        name = os.path.basename(path)
        if name.endswith(".partial"):
            name = name[:-len(".partial")]
        self.stem = name[:-3] if name.endswith(".h5") else os.path.splitext(name)[0]
        # The x-only tables (/drift_state has several rows per x, one per composition bin).
        self.drift_groups = sorted((g for g in self.groups
                                    if g == "drift" or (g.startswith("drift_") and g != "drift_state")),
                                   key=lambda g: (g != "drift", g != "drift_early", g != "drift_late", g))
        self._snapshot_times = None

    def snapshot_times(self):
        if self._snapshot_times is None:
            self._snapshot_times = tio.snapshot_times(self.path, self.allow_partial) \
                if "snapshots" in self.groups else []
        return self._snapshot_times

    def has(self, what):
        """Whether the file holds the data figure `what` needs."""
        if what in ("surface", "section"):
            return bool(self.snapshot_times())
        if what == "index":
            return "series" in self.groups
        if what == "drift":
            return bool(self.drift_groups)
        return "profiles" in self.groups

    def needs(self, what):
        """What the figure `what` needs, as said in an error naming the file."""
        return {"surface": "snapshots (/snapshots)", "section": "snapshots (/snapshots)",
                "index": "group /series", "drift": "drift table (/drift, /drift_early, /drift_late)",
                "spacetime": "group /profiles"}[what]

    def case_value(self, dotted, default=None):
        node = self.case
        for k in dotted.split("."):
            if not isinstance(node, dict) or k not in node:
                if default is not None:
                    return default
                raise BadInput("%s: its stored case has no %s" % (self.path, dotted))
            node = node[k]
        return node

    def radius_mm(self):
        r = self.case_value("tumbler.radius_m", default=self.attrs.get("radius"))
        if r is None:
            raise BadInput("%s: neither the case's tumbler.radius_m nor a root attribute radius" % self.path)
        return 1e3 * float(r)

    def diameters_mm(self):
        return (float(self.case_value("particles.small.d_mm")), float(self.case_value("particles.large.d_mm")))

    def label(self):
        seed = self.case_value("run.seed", default="?")
        return "%s (seed %s)" % (self.stem, seed)


def in_mm(q, what):
    """A length Quantity in mm (its unit must be m or mm)."""
    if q.unit == "m":
        return q.values * 1e3
    if q.unit == "mm":
        return np.asarray(q.values, dtype=float)
    raise BadInput("%s is in %r, not a length" % (what, q.unit))


def in_s(q, what):
    if q.unit != "s":
        raise BadInput("%s is in %r, not s" % (what, q.unit))
    return q.values


def pick_snapshot(run, snapshot=None, time=None):
    """The position in run.snapshot_times() of the last snapshot, of --snapshot N (negative counts
    from the end) or of the one nearest --time T."""
    times = run.snapshot_times()
    if not times:
        raise BadInput("%s has no snapshots (/snapshots)" % run.path)
    if snapshot is not None:
        if not -len(times) <= snapshot < len(times):
            raise BadInput("%s: --snapshot %d, but it has %d snapshots (0 to %d, or -1 for the last)"
                           % (run.path, snapshot, len(times), len(times) - 1))
        return snapshot % len(times)
    if time is not None:
        t = np.array([s[1] for s in times])
        return int(np.argmin(np.abs(t - time)))
    return len(times) - 1


# ---------------------------------------------------------------------------------------------
# Numbers the figures draw (exposed for the tests)

def index_band(times, values):
    """Mean and standard error of I(t) across runs on a common time grid.

    times, values: one 1-D array per run (times strictly increasing). The grid is the times of the
    run that ends first, within [latest start, earliest end]; every run is interpolated linearly
    onto it (exact where the runs share their sampling, as seeds of one case do: then this is
    `tumbler combine`'s mean and error). Returns (grid, mean, se) with se = s / sqrt(n), s the
    sample standard deviation (n - 1) across the n runs. Needs n >= 2 and overlapping runs."""
    if len(times) != len(values) or len(times) < 2:
        raise ValueError("index_band needs two or more runs (got %d time and %d value arrays)"
                         % (len(times), len(values)))
    ts = [np.asarray(t, dtype=float) for t in times]
    vs = [np.asarray(v, dtype=float) for v in values]
    for k, (t, v) in enumerate(zip(ts, vs)):
        if t.ndim != 1 or t.shape != v.shape or t.size == 0:
            raise ValueError("run %d: %s times and %s values" % (k, t.shape, v.shape))
        if np.any(np.diff(t) <= 0):
            raise ValueError("run %d: its times are not strictly increasing" % k)
    lo = max(t[0] for t in ts)
    hi = min(t[-1] for t in ts)
    if lo > hi:
        raise ValueError("the runs do not overlap in time (latest start %g after earliest end %g)" % (lo, hi))
    first_end = min(range(len(ts)), key=lambda k: ts[k][-1])
    grid = ts[first_end][(ts[first_end] >= lo) & (ts[first_end] <= hi)]
    stack = np.vstack([np.interp(grid, t, v) for t, v in zip(ts, vs)])
    n = stack.shape[0]
    mean = stack.mean(axis=0)
    se = stack.std(axis=0, ddof=1) / np.sqrt(n)
    return grid, mean, se


def drift_standard_error(var, n):
    """Standard error of a bin's mean drift from its sample variance and count: sqrt(var / n)
    (dem/analysis/src/drift.cpp writes the same as se_dx_*); NaN where n < 1."""
    var = np.asarray(var, dtype=float)
    n = np.asarray(n, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n >= 1, np.sqrt(var / n), np.nan)


def spacetime_array(path, allow_partial=False):
    """(t [s] (n,), x [mm] (n_x,), c_large (n, n_x)) of /profiles, as the spacetime figure draws
    it: row k is the profile at t[k]; c_large exactly as stored (NaN outside the bed)."""
    p = tio.read_profiles(path, allow_partial)
    return in_s(p.t, path + " /profiles time"), in_mm(p.x, path + " /profiles x"), p.c_large.values


def case_key(case):
    """The case without the keys that may differ between seeds (MAY_DIFFER), as comparable text."""
    c = json.loads(json.dumps(case))
    for dotted in MAY_DIFFER:
        section, key = dotted.split(".")
        if isinstance(c.get(section), dict):
            c[section].pop(key, None)
    return json.dumps(c, sort_keys=True)


def section_selection(y_mm, r_large_mm):
    """Particles within one large radius of the plane y = 0."""
    return np.abs(y_mm) <= r_large_mm


def scale_bar_mm(radius_mm):
    """A round length (1, 2 or 5 times a power of ten) of about a third of R, at most."""
    target = radius_mm / 3.0
    e = 10.0 ** np.floor(np.log10(target))
    for m in (5, 2, 1):
        if m * e <= target:
            return m * e
    return e


# ---------------------------------------------------------------------------------------------
# Figures: each returns a matplotlib Figure and a short description for the line printed

def _partial_note(run):
    return " (partial run)" if run.partial else ""


def figure_particles(run, position, view):
    """The surface seen along gravity (view "surface") or the y = 0 section (view "section")."""
    (snap,) = tio.read_snapshots(run.path, which=[position], allow_partial=run.allow_partial)
    f = snap.fields
    for k in ("x", "y", "z", "radius", "species"):
        if k not in f:
            raise BadInput("%s: snapshot %s has no dataset %s" % (run.path, snap.name, k))
    x, y, z, r = (in_mm(f[k], "%s snapshot %s %s" % (run.path, snap.name, k)) for k in ("x", "y", "z", "radius"))
    species = f["species"].values
    R = run.radius_mm()
    d_small, d_large = run.diameters_mm()
    if view == "surface":
        keep = np.flatnonzero(species >= 0)
        order = keep[np.argsort(z[keep], kind="stable")]          # increasing z: the topmost on top
        h, v = x[order], y[order]
        ylabel = "y [mm]"
        what = "free surface seen along gravity"
    else:
        keep = np.flatnonzero(section_selection(y, d_large / 2.0))
        order = keep[np.argsort(-np.abs(y[keep]), kind="stable")]  # nearest the plane on top
        h, v = x[order], z[order]
        ylabel = "z [mm]"
        what = "section y = 0 (|y| \u2264 %g mm)" % (d_large / 2.0)
    sp = species[order]
    colours = np.array([SMALL if s == 0 else LARGE if s == 1 else WALL for s in sp]).reshape(-1, 3)

    fig = Figure(figsize=(3.6, 4.0), layout="constrained")
    ax = fig.add_subplot()
    discs = EllipseCollection(2 * r[order], 2 * r[order], np.zeros(order.size), units="xy",
                              offsets=np.column_stack([h, v]), offset_transform=ax.transData,
                              facecolors=colours, edgecolors=(0, 0, 0, 0.45), linewidths=0.12)
    discs.set_gid("particles")
    ax.add_collection(discs)
    ax.add_patch(Circle((0, 0), R, fill=False, edgecolor="k", linewidth=0.9, zorder=3))
    lim = 1.05 * R
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (rotation axis)")
    ax.set_ylabel(ylabel)
    bar = scale_bar_mm(R)
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, "%g mm" % bar, loc="lower right", pad=0.2, borderpad=0.3,
                                  sep=2, frameon=False, size_vertical=bar / 25.0))
    handles = [Patch(facecolor=SMALL, edgecolor="k", linewidth=0.3, label="small d = %g mm" % d_small),
               Patch(facecolor=LARGE, edgecolor="k", linewidth=0.3, label="large d = %g mm" % d_large)]
    if np.any(sp < 0):
        d_wall = run.case_value("tumbler.wall_particle_d_mm", default=float("nan"))
        handles.append(Patch(facecolor=WALL, edgecolor="k", linewidth=0.3, label="wall d = %g mm" % d_wall))
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(handles),
              handlelength=1.0, columnspacing=1.0, borderaxespad=0.2)
    fig.suptitle("%s%s\n%s, t = %.2f s" % (run.stem, _partial_note(run), what, snap.time))
    return fig, "t = %.4g s, %d particles" % (snap.time, order.size)


def seeds_name(runs):
    """A name for the seeds of one case: their stems' common start without a trailing seed tag
    ("study-smooth-f30-s1", "-s2" -> "study-smooth-f30"), else the first run's case.name."""
    prefix = os.path.commonprefix([r.stem for r in runs])
    prefix = re.sub(r"[-_.]?(seed|s)?$", "", prefix) if all(r.stem[len(prefix):][:1].isdigit() for r in runs) \
        else prefix.rstrip("-_.")
    return prefix or runs[0].case_value("case.name", default=runs[0].stem)


def figure_index(runs):
    """I(t) of every run; mean +- SE across the seeds of each case given more than once."""
    fig = Figure(figsize=(4.6, 3.8), layout="constrained")
    ax = fig.add_subplot()
    groups = {}
    for run in runs:
        groups.setdefault(case_key(run.case), []).append(run)
    palette = matplotlib.colormaps["tab10"].colors
    bands = 0
    for g, members in enumerate(groups.values()):
        colour = palette[g % len(palette)]
        series = []
        for k, run in enumerate(members):
            s = tio.read_series(run.path, run.allow_partial)
            if "time" not in s or "segregation_index" not in s:
                raise BadInput("%s: /series has no %s" % (run.path, "time" if "time" not in s else "segregation_index"))
            t, i = in_s(s["time"], run.path + " /series/time"), s["segregation_index"].values
            if t.size == 0:
                raise BadInput("%s: /series is empty" % run.path)
            series.append((t, i))
            alone = len(members) == 1
            ax.plot(t, i, color=colour, linewidth=1.2 if alone else 0.7, alpha=1.0 if alone else 0.55,
                    linestyle=("-", "--", ":", "-.")[k % 4] if not alone else "-",
                    label=run.label() + _partial_note(run))
        if len(members) >= 2:
            seeds = [run.case_value("run.seed", default=None) for run in members]
            if len(set(seeds)) != len(seeds):
                print("tumbler_plot: note: %s: two of these runs have the same run.seed, so no mean over seeds"
                      % ", ".join(run.path for run in members), file=sys.stderr)
                continue
            try:
                grid, mean, se = index_band([t for t, _ in series], [i for _, i in series])
            except ValueError as e:
                raise BadInput("%s: %s" % (", ".join(run.path for run in members), e)) from None
            name = seeds_name(members)
            band = ax.fill_between(grid, mean - se, mean + se, color=colour, alpha=0.25, linewidth=0,
                                   label="%s: mean \u00b1 1 SE over %d seeds" % (name, len(members)))
            band.set_gid("band%d" % bands)
            (line,) = ax.plot(grid, mean, color=colour, linewidth=1.6)
            line.set_gid("mean%d" % bands)
            bands += 1
    # The sign convention on the axis: I = 0 always in view with the no-pattern band |I| <= 0.05
    # (docs/results.md), LSL named above it and SLS below.
    ax.axhspan(-NO_PATTERN, NO_PATTERN, color="0.93", linewidth=0, zorder=0,
               label="|I| \u2264 %g: no pattern" % NO_PATTERN)
    ax.axhline(0.0, color="0.4", linewidth=0.6, zorder=0)
    lo, hi = ax.get_ylim()
    ax.set_ylim(min(lo, -2 * NO_PATTERN), max(hi, 2 * NO_PATTERN))
    side = ax.get_yaxis_transform()
    ax.text(0.01, NO_PATTERN, "\u2191 LSL (large at the poles)", transform=side, va="bottom", fontsize=7, color="0.3")
    ax.text(0.01, -NO_PATTERN, "\u2193 SLS (small at the poles)", transform=side, va="top", fontsize=7, color="0.3")
    ax.set_xlabel("t [s] (rotation)")
    ax.set_ylabel("segregation index I   (< 0: SLS, > 0: LSL)")
    ax.set_xlim(left=0)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=7)
    return fig, "%d run(s), %d mean band(s)" % (len(runs), bands)


def _drift_title(run, group):
    a = run.attrs
    if group == "drift":
        return "all passes"
    w = group[len("drift_"):]
    lo, hi, n = a.get("drift_%s_from_s" % w), a.get("drift_%s_to_s" % w), a.get("drift_%s_passes" % w)
    if lo is None or hi is None:
        return group
    span = ("entries t \u2265 %g s" % lo) if not np.isfinite(hi) else ("entries %g\u2013%g s" % (lo, hi))
    return "%s: %s%s" % (w, span, "" if n is None else ", %d passes" % n)


def figure_drift(run):
    """Per-pass axial drift against x, one panel per drift table, error bars of one SE."""
    d_small, d_large = run.diameters_mm()
    n = len(run.drift_groups)
    fig = Figure(figsize=(2.6 * n + 0.6, 2.8), layout="constrained")
    axes = fig.subplots(1, n, sharex=True, sharey=True, squeeze=False)[0]
    R = run.radius_mm()
    axes[0].set_xlim(-R, R)
    rows = []
    for ax, group in zip(axes, run.drift_groups):
        d = tio.read_drift(run.path, group, run.allow_partial)
        for col in ("x_m", "mean_dx_small_m", "mean_dx_large_m", "var_dx_small_m2", "var_dx_large_m2",
                    "n_small", "n_large"):
            if col not in d:
                raise BadInput("%s: /%s has no column %s" % (run.path, group, col))
        x = in_mm(d["x_m"], "%s /%s/x_m" % (run.path, group))
        for sp, colour, marker, dd in (("small", SMALL, "o", d_small), ("large", LARGE, "s", d_large)):
            mean = in_mm(d["mean_dx_%s_m" % sp], "%s /%s/mean_dx_%s_m" % (run.path, group, sp))
            if d["var_dx_%s_m2" % sp].unit not in ("m^2", "m2"):
                raise BadInput("%s /%s/var_dx_%s_m2 is in %r, not m^2" % (run.path, group, sp,
                                                                          d["var_dx_%s_m2" % sp].unit))
            se = 1e3 * drift_standard_error(d["var_dx_%s_m2" % sp].values, d["n_%s" % sp].values)
            c = ax.errorbar(x, mean, yerr=se, fmt=marker, markersize=3, color=colour, ecolor=colour,
                            elinewidth=0.8, capsize=1.5, label="%s d = %g mm" % (sp, dd))
            c.lines[0].set_gid("%s:%s" % (group, sp))
        ax.axhline(0.0, color="0.4", linewidth=0.6, zorder=0)
        if x.size == 0:
            ax.text(0.5, 0.5, "no bin with passes", transform=ax.transAxes, ha="center", va="center")
        ax.set_title(_drift_title(run, group), fontsize=8)
        ax.set_xlabel("entry x [mm]")
        rows.append("%s %d bins" % (group, x.size))
    axes[0].set_ylabel("mean axial drift per pass \u0394x [mm]")
    axes[0].legend(loc="best", fontsize=7)
    fig.suptitle("%s%s: per-pass axial drift (\u00b1 1 SE)" % (run.stem, _partial_note(run)))
    return fig, ", ".join(rows)


def _edges(c, fallback_width):
    """Cell edges around the centres c (midpoints; half a spacing beyond the ends)."""
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        return np.array([c[0] - fallback_width / 2, c[0] + fallback_width / 2])
    mid = (c[1:] + c[:-1]) / 2
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


CMAP = LinearSegmentedColormap.from_list("small_to_large", [SMALL, (1, 1, 1), LARGE])
CMAP.set_bad((1, 1, 1, 0))


def figure_spacetime(run):
    """c_large(x, t): x across, t up, colour from the small species' blue (0) to the large red (1)."""
    try:
        t, x, c = spacetime_array(run.path, run.allow_partial)
    except (KeyError, ValueError) as e:
        raise BadInput(e.args[0]) from None
    fig = Figure(figsize=(4.2, 3.4), layout="constrained")
    ax = fig.add_subplot()
    interval = run.case_value("output.profile_interval_s", default=1.0)
    mesh = ax.pcolormesh(_edges(x, 1.0), _edges(t, float(interval)), c, cmap=CMAP, vmin=0.0, vmax=1.0,
                         shading="flat", rasterized=True)
    mesh.set_gid("c_large")
    R = run.radius_mm()
    ax.set_xlim(-R, R)
    ax.set_xlabel("x [mm] (rotation axis)")
    ax.set_ylabel("t [s] (rotation)")
    bar = fig.colorbar(mesh, ax=ax)
    bar.set_label("c_large (share of large particles)")
    fig.suptitle("%s%s\naxial concentration of large particles" % (run.stem, _partial_note(run)))
    return fig, "%d profiles of %d points, t = %.4g to %.4g s" % (t.size, x.size, t[0], t[-1])


# ---------------------------------------------------------------------------------------------
# Outputs: the marks, the claim before any work, the temporary file renamed into place

METADATA = {"png": lambda title: {"Software": PROGRAM, "Title": title},
            "pdf": lambda title: {"Creator": PROGRAM, "Title": title, "CreationDate": None},
            "svg": lambda title: {"Creator": PROGRAM, "Title": title, "Date": None}}


def png_text_chunks(data):
    """The (keyword, text) pairs of a PNG's tEXt chunks, or None when `data` is not a whole PNG
    (no signature, a chunk cut short or with a wrong CRC, no IEND)."""
    if not data.startswith(PNG_SIGNATURE):
        return None
    out, pos = [], len(PNG_SIGNATURE)
    while pos + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            return None
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) & 0xffffffff != crc:
            return None
        if kind == b"tEXt":
            key, _, text = body.partition(b"\0")
            out.append((key.decode("latin-1"), text.decode("latin-1")))
        if kind == b"IEND":
            return out
        pos += 12 + length
    return None


def _pdf_creator(data):
    m = None
    for m in re.finditer(rb"trailer\s*<<(.*?)>>", data, re.S):
        pass
    if m is None:
        return None
    info = re.search(rb"/Info\s+(\d+)\s+(\d+)\s+R", m.group(1))
    if info is None:
        return None
    obj = re.search(rb"(?:^|[\r\n])" + info.group(1) + rb"\s+" + info.group(2) + rb"\s+obj\s*<<(.*?)>>\s*endobj",
                    data, re.S)
    if obj is None:
        return None
    creator = re.search(rb"/Creator\s*\(((?:[^()\\]|\\.)*)\)", obj.group(1))
    return None if creator is None else creator.group(1).decode("latin-1")


def _svg_creator(data):
    m = re.search(rb"<metadata>.*?</metadata>", data[:1 << 16], re.S)
    if m is None:
        return None
    try:
        meta = ET.fromstring(m.group(0))
    except ET.ParseError:
        return None
    dc, cc = "{http://purl.org/dc/elements/1.1/}", "{http://creativecommons.org/ns#}"
    node = meta.find(".//%screator/%sAgent/%stitle" % (dc, cc, dc))
    return None if node is None else node.text


def written_by_this_program(path, fmt):
    """Whether `path` is a complete figure of format `fmt` that carries this program's mark:
    PNG tEXt Software = tumbler; PDF Info /Creator (tumbler); SVG metadata creator tumbler."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return False
    if fmt == "png":
        chunks = png_text_chunks(data)
        return chunks is not None and ("Software", PROGRAM) in chunks
    if fmt == "pdf":
        return data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF") and _pdf_creator(data) == PROGRAM
    if fmt == "svg":
        return data.rstrip().endswith(b"</svg>") and _svg_creator(data) == PROGRAM
    return False


def _same_file(a, b):
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def claim_output(path, fmt, force, inputs):
    """Refuse (BadInput) an output that may not be written; create its missing folder. Returns
    whether an existing file (this program's) is to be replaced."""
    for i in inputs:
        if _same_file(path, i):
            raise BadInput("%s is an input of this command (%s); refusing to write onto it" % (path, i))
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.lexists(path):
        if os.path.isdir(path):
            raise BadInput("%s is a folder; refusing to replace it" % path)
        if not os.path.isfile(path):
            raise BadInput("%s is not a regular file; refusing to replace it" % path)
        if not force:
            raise BadInput("%s exists; refusing to overwrite it (use --force to replace it)" % path)
        if not written_by_this_program(path, fmt):
            raise BadInput("%s exists and was not written by tumbler (no %s mark); refusing to replace it, "
                           "also with --force" % (path, {"png": "tEXt Software = tumbler",
                                                          "pdf": "/Creator (tumbler)",
                                                          "svg": "creator tumbler"}[fmt]))
        replace = True
    else:
        replace = False
    if os.path.lexists(folder) and not os.path.isdir(folder):
        raise BadInput("%s: %s is not a folder" % (path, folder))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise BadInput("cannot create the folder %s for %s: %s" % (folder, path, e.strerror)) from None
    return replace


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_figure(fig, path, fmt, replace, title=""):
    """Save `fig` to a temporary file beside `path` with this program's mark, check the mark, and
    move it into place: over the existing file only when `replace` (claimed as this program's, and
    checked again just before), else only if `path` still does not exist."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt, metadata=METADATA[fmt](title))
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        if not written_by_this_program(tmp, fmt):
            raise RuntimeError("%s: the figure just written does not carry its mark (matplotlib %s)"
                               % (tmp, matplotlib.__version__))
        if replace:
            if os.path.lexists(path) and not written_by_this_program(path, fmt):
                raise BadInput("%s was replaced by another program's file meanwhile; leaving it" % path)
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)          # fails if the name appeared meanwhile: never clobbers
                os.unlink(tmp)
            except FileExistsError:
                raise BadInput("%s appeared meanwhile; refusing to overwrite it" % path) from None
            except OSError as e:
                if e.errno not in (errno.EPERM, errno.EOPNOTSUPP, errno.EMLINK, errno.ENOSYS):
                    raise
                if os.path.lexists(path):
                    raise BadInput("%s appeared meanwhile; refusing to overwrite it" % path) from None
                os.replace(tmp, path)       # a file system without hard links
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise


# ---------------------------------------------------------------------------------------------
# The command

def parse_what(text):
    names = [w.strip() for w in text.split(",") if w.strip()]
    unknown = [w for w in names if w not in WHATS]
    if unknown or not names:
        raise BadInput("--what %s: unknown figure %s; choose from %s" %
                       (text, ", ".join(repr(w) for w in unknown) or "(none given)", ", ".join(WHATS)))
    return list(dict.fromkeys(names))


def plan(args):
    """The runs, and the figures to draw: [(what, [runs], output path, snapshot position)]."""
    for k, a in enumerate(args.runs):
        for b in args.runs[:k]:
            if _same_file(a, b):
                raise BadInput("%s is the same file as %s: give each run once" % (a, b))
    runs = [Run(p, args.allow_partial) for p in args.runs]
    explicit = args.what is not None
    whats = parse_what(args.what) if explicit else list(WHATS)
    if explicit:
        for run in runs:
            for w in whats:
                if not run.has(w):
                    raise BadInput("%s has no %s, which --what %s needs" % (run.path, run.needs(w), w))
    if args.time is not None and not np.isfinite(args.time):
        raise BadInput("--time %s: not a number of seconds" % args.time)

    def out(run, w):
        folder = args.out_dir if args.out_dir is not None else (os.path.dirname(run.path) or ".")
        return os.path.join(folder, "%s_%s.%s" % (run.stem, w, args.format))

    jobs = []
    for w in whats:
        if w == "index":
            have = [r for r in runs if r.has("index")]
            for r in runs:
                if r not in have:
                    print("tumbler_plot: note: %s has no /series: not in the index figure" % r.path, file=sys.stderr)
            if have:
                jobs.append(("index", have, out(have[0], "index"), None))
            continue
        for run in runs:
            if not run.has(w):
                print("tumbler_plot: note: %s has no %s: no %s figure" % (run.path, run.needs(w), w), file=sys.stderr)
                continue
            pos = pick_snapshot(run, args.snapshot, args.time) if w in ("surface", "section") else None
            jobs.append((w, [run], out(run, w), pos))
    if not jobs:
        raise BadInput("nothing to draw: %s hold none of the data the figures need" % ", ".join(args.runs))
    seen = {}
    for w, rs, path, _ in jobs:
        key = os.path.abspath(path)
        if key in seen:
            raise BadInput("%s would be written twice (from %s and %s): give --out-dir or rename a run"
                           % (path, seen[key], rs[0].path))
        seen[key] = rs[0].path
    return runs, jobs


def read_sweep_table(path):
    """The table `tumbler sweep collect` writes: (axis names, first-key names, rows as dicts)."""
    import csv
    with open(path, newline="") as fh:
        first = fh.readline()
        if not first.startswith("# tumbler sweep collect"):
            raise BadInput("%s is not a table of tumbler sweep collect" % path)
        reader = csv.DictReader(fh)
        rows = list(reader)
        fields = reader.fieldnames or []
    n_axes = fields.index("seeds") // 2
    return fields[:n_axes], fields[n_axes:2 * n_axes], rows


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def figure_sweep(path):
    """I_inf of the DEM (± SE over seeds) and of the reduced model against the first axis whose
    values are numbers, one curve per combination of the other axes (the paper's Figs. 7, 14)."""
    axes, keys, rows = read_sweep_table(path)
    numeric = [k for k, key in enumerate(keys) if rows and all(_number(r[key]) is not None for r in rows)]
    xa = numeric[0] if numeric else 0
    others = [k for k in range(len(axes)) if k != xa]
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.subplots()
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[axes[k]] for k in others), []).append(r)
    for n, (label, rs) in enumerate(sorted(groups.items())):
        rs.sort(key=lambda r: _number(r[keys[xa]]) if numeric else r[axes[xa]])
        x = [(_number(r[keys[xa]]) if numeric else i) for i, r in enumerate(rs)]
        name = ", ".join(label) if label else "DEM"
        y = [_number(r["dem_I_inf"]) for r in rs]
        e = [_number(r["dem_I_err"]) or 0.0 for r in rs]
        keep = [i for i, v in enumerate(y) if v is not None]
        colour = "C%d" % n
        if keep:
            ax.errorbar([x[i] for i in keep], [y[i] for i in keep], yerr=[e[i] for i in keep], fmt="o-", color=colour,
                        capsize=3, label="DEM %s" % name)
        yp = [_number(r["pred_I_inf"]) for r in rs]
        keep = [i for i, v in enumerate(yp) if v is not None]
        if keep:
            ax.plot([x[i] for i in keep], [yp[i] for i in keep], "s--", color=colour, mfc="none",
                    label="reduced model %s" % name)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel(keys[xa] if numeric else axes[xa])
    if not numeric:
        ax.set_xticks(range(len(sorted({r[axes[xa]] for r in rows}))))
    ax.set_ylabel("$I_\\infty$   (< 0: SLS, > 0: LSL)")
    ax.set_title("sweep %s: I_inf over seeds (± SE)" % os.path.basename(os.path.dirname(os.path.abspath(path))))
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig, "%d rows against %s" % (len(rows), keys[xa] if numeric else axes[xa])


def sweep_main(argv):
    ap = argparse.ArgumentParser(prog="tumbler_plot.py sweep", description="I_inf of a sweep from its collected table")
    ap.add_argument("table", help="the CSV of tumbler sweep collect")
    ap.add_argument("--out", required=True, help="the figure (.png, .pdf or .svg)")
    ap.add_argument("--force", action="store_true", help="replace a figure this program wrote")
    args = ap.parse_args(argv)
    fmt = os.path.splitext(args.out)[1].lstrip(".").lower() or "png"
    try:
        if fmt not in FORMATS:
            raise BadInput("--out %s: the format must be one of %s" % (args.out, ", ".join(FORMATS)))
        replace = claim_output(args.out, fmt, args.force, [args.table])
        fig, note = figure_sweep(args.table)
        write_figure(fig, args.out, fmt, replace, title="sweep")
        print("tumbler_plot: wrote %s (sweep: %s)" % (args.out, note))
    except (BadInput, OSError) as e:
        print("tumbler_plot: error: %s" % e, file=sys.stderr)
        return 2
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "sweep":
        return sweep_main(argv[1:])
    ap = argparse.ArgumentParser(prog="tumbler_plot.py", description=__doc__.split("\n\n")[0],
                                 epilog="Figures and rules: see the module docstring (python/tumbler_plot.py).")
    ap.add_argument("runs", nargs="+", metavar="RUN.h5", help="run files (tumbler run)")
    ap.add_argument("--what", help="comma-separated figures among %s (default: all the files have)" % ", ".join(WHATS))
    ap.add_argument("--out-dir", help="folder for the figures (default: each run file's folder); created if missing")
    ap.add_argument("--format", default="png", choices=FORMATS)
    which = ap.add_mutually_exclusive_group()
    which.add_argument("--snapshot", type=int, help="surface/section of snapshot N (0 the first, -1 the last)")
    which.add_argument("--time", type=float, help="surface/section of the snapshot nearest T seconds of rotation")
    ap.add_argument("--force", action="store_true", help="replace figures this program wrote")
    ap.add_argument("--allow-partial", action="store_true", help="read unfinished (.partial, complete = 0) runs")
    args = ap.parse_args(argv)
    try:
        runs, jobs = plan(args)
        inputs = [r.path for r in runs]
        replace = {path: claim_output(path, args.format, args.force, inputs) for _, _, path, _ in jobs}
        for w, rs, path, pos in jobs:
            if w in ("surface", "section"):
                fig, note = figure_particles(rs[0], pos, w)
                t = rs[0].snapshot_times()[pos][1]
                if args.time is not None and abs(t - args.time) > 1e-9 * max(1.0, abs(args.time)):
                    note += " (nearest to --time %g s)" % args.time
            elif w == "index":
                fig, note = figure_index(rs)
            elif w == "drift":
                fig, note = figure_drift(rs[0])
            else:
                fig, note = figure_spacetime(rs[0])
            write_figure(fig, path, args.format, replace[path], title="%s %s" % (rs[0].stem, w))
            print("tumbler_plot: wrote %s (%s: %s)" % (path, w, note))
    except BadInput as e:
        print("tumbler_plot: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
