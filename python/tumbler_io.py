"""Read a tumbler run file (HDF5, docs/case-files.md "Run output") into numpy arrays with units.

Needs only h5py and numpy (Debian: python3-h5py python3-numpy, for /usr/bin/python3).

    import tumbler_io as tio
    s = tio.read_series("out/study/study-smooth-f30-s1.h5")
    s["segregation_index"].values, s["time"].unit          # array, "s"

Units. A dataset's unit is its `units` attribute when it has one. Otherwise it is read from the
name: the bare names in BARE_UNITS (`time`, snapshot and profile `x, y, z, radius, vx.., wx..`),
else the longest matching suffix in SUFFIX_UNITS (`_m_s` m/s, `_m2` m^2, `_deg` deg, `_J` J,
`_s` s, `_m` m), else dimensionless (""). So `surface_speed_m_s` is m/s, `var_dx_small_m2` m^2,
`p0_small_count` and `segregation_index` "".

Partial files. Every reader refuses a file whose name ends in `.partial` or whose root attribute
`complete` is not 1 (or missing) with a ValueError naming the file; pass allow_partial=True to
read a run that is still going or died. With allow_partial=True the file is opened without HDF5's
file lock (h5py `locking=False`, like `HDF5_USE_FILE_LOCKING=FALSE`): a running `tumbler run`
holds its `.partial` open, and a locked open of it fails with "unable to lock file". The writer
flushes after every write, so what is read is its last flushed state.

The case. `read_case` parses the resolved case the run stored (`case_toml`, docs/case-files.md)
into nested dicts (Python's tomllib); `snapshot_times` lists the snapshots' names and times
without reading their particles.
"""
import tomllib
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple

import h5py
import numpy as np

SUFFIX_UNITS = (("_m_s", "m/s"), ("_m2", "m^2"), ("_deg", "deg"), ("_J", "J"), ("_s", "s"), ("_m", "m"))
BARE_UNITS = {"time": "s", "x": "m", "y": "m", "z": "m", "radius": "m",
              "vx": "m/s", "vy": "m/s", "vz": "m/s", "wx": "rad/s", "wy": "rad/s", "wz": "rad/s"}


class Quantity(NamedTuple):
    """An array and its unit ("" for dimensionless)."""
    values: np.ndarray
    unit: str


class Profiles(NamedTuple):
    """Axial profiles: t (n,), x (n_x,), c_small and c_large (n, n_x)."""
    t: Quantity
    x: Quantity
    c_small: Quantity
    c_large: Quantity


class Snapshot(NamedTuple):
    """One snapshot: its group name, time [s], step and per-particle fields."""
    name: str
    time: float
    step: int
    fields: Dict[str, Quantity]


def unit_of(name: str, attrs=None) -> str:
    """The unit of a dataset called `name` (rule in the module docstring)."""
    if attrs is not None and "units" in attrs:
        return _decode(attrs["units"])
    if name in BARE_UNITS:
        return BARE_UNITS[name]
    for suffix, unit in SUFFIX_UNITS:
        if name.endswith(suffix):
            return unit
    return ""


def _decode(v):
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _open(path, allow_partial: bool) -> h5py.File:
    path = str(path)
    if allow_partial:
        return h5py.File(path, "r", locking=False)   # a running writer holds the lock (module docstring)
    refuse = "%s is not a finished run file (%s); pass allow_partial=True to read it anyway"
    if path.endswith(".partial"):                    # before opening: a running writer holds its lock
        raise ValueError(refuse % (path, "its name ends in .partial"))
    f = h5py.File(path, "r")
    complete = f.attrs.get("complete")
    if complete is None or int(complete) != 1:
        f.close()
        why = "it has no 'complete' attribute" if complete is None else "its attribute complete = %s" % complete
        raise ValueError(refuse % (path, why))
    return f


def _quantity(ds: h5py.Dataset) -> Quantity:
    return Quantity(np.asarray(ds[()]), unit_of(ds.name.rsplit("/", 1)[-1], ds.attrs))


def groups(path, allow_partial: bool = False) -> List[str]:
    """The top-level groups of the file (series, profiles, snapshots, drift, ...)."""
    with _open(path, allow_partial) as f:
        return sorted(k for k in f if isinstance(f[k], h5py.Group))


def attributes(path, allow_partial: bool = False) -> dict:
    """The root attributes, strings decoded, numbers as Python scalars."""
    with _open(path, allow_partial) as f:
        return {k: _decode(v) for k, v in f.attrs.items()}


def read_table(path, group: str, allow_partial: bool = False) -> Dict[str, Quantity]:
    """Every dataset of a column group (/series, /drift, /trajectories, ...) as name -> Quantity."""
    with _open(path, allow_partial) as f:
        if group not in f:
            raise KeyError("%s has no group /%s" % (path, group))
        g = f[group]
        return {k: _quantity(g[k]) for k in sorted(g) if isinstance(g[k], h5py.Dataset)}


def read_series(path, allow_partial: bool = False) -> Dict[str, Quantity]:
    """The time series (/series): `time` [s], `segregation_index`, `angle_of_repose_deg`, ..."""
    return read_table(path, "series", allow_partial)


def read_drift(path, group: str = "drift", allow_partial: bool = False) -> Dict[str, Quantity]:
    """A drift table: group "drift", "drift_early" or "drift_late" (x_m, mean_dx_small_m, ...)."""
    return read_table(path, group, allow_partial)


def read_profiles(path, allow_partial: bool = False) -> Profiles:
    """All axial profiles stacked in time order; refuses profiles on different x grids."""
    with _open(path, allow_partial) as f:
        g = f.get("profiles")
        names = sorted(g) if g is not None else []
        if not names:
            raise KeyError("%s has no profiles" % path)
        t = np.array([float(g[n].attrs["time"]) for n in names])
        x = np.asarray(g[names[0]]["x"][()])
        for n in names[1:]:
            if not np.array_equal(g[n]["x"][()], x):
                raise ValueError("%s: profile %s is on a different x grid from %s" % (path, n, names[0]))
        cs = np.stack([g[n]["c_small"][()] for n in names])
        cl = np.stack([g[n]["c_large"][()] for n in names])
        g0 = g[names[0]]
        return Profiles(Quantity(t, "s"), Quantity(x, unit_of("x", g0["x"].attrs)),
                        Quantity(cs, unit_of("c_small", g0["c_small"].attrs)),
                        Quantity(cl, unit_of("c_large", g0["c_large"].attrs)))


def read_snapshots(path, which: Optional[Sequence[int]] = None, allow_partial: bool = False) -> List[Snapshot]:
    """Snapshots in time order (all, or the positions listed in `which`, e.g. [-1] for the last)."""
    with _open(path, allow_partial) as f:
        g = f.get("snapshots")
        names = sorted(g) if g is not None else []
        if which is not None:
            names = [names[i] for i in which]
        out = []
        for n in names:
            s = g[n]
            out.append(Snapshot(n, float(s.attrs["time"]), int(s.attrs.get("step", -1)),
                                {k: _quantity(s[k]) for k in sorted(s) if isinstance(s[k], h5py.Dataset)}))
        return out


def read_case(path, allow_partial: bool = False) -> dict:
    """The resolved case stored in the run file (root attribute `case_toml`) as nested dicts:
    read_case(run)["particles"]["small"]["d_mm"], read_case(run)["tumbler"]["radius_m"].
    A KeyError naming the file when the attribute is missing, a ValueError when it is not TOML."""
    with _open(path, allow_partial) as f:
        if "case_toml" not in f.attrs:
            raise KeyError("%s has no case_toml attribute (not a tumbler run file?)" % path)
        text = _decode(f.attrs["case_toml"])
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError("%s: its case_toml attribute is not TOML: %s" % (path, e)) from None


def snapshot_times(path, allow_partial: bool = False) -> List[Tuple[str, float]]:
    """(group name, time [s]) of every snapshot in time order, without reading the particles;
    position k is what read_snapshots(path, which=[k]) reads. Empty when there are none."""
    with _open(path, allow_partial) as f:
        g = f.get("snapshots")
        names = sorted(g) if g is not None else []
        return [(n, float(g[n].attrs["time"])) for n in names]
