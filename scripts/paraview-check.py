"""Opens a run's XDMF sidecar in ParaView and checks what it reads against the HDF5 file.

ParaView is not a dependency (437 MB, not in CI): run this where it is installed (Debian
packages paraview, python3-paraview; xvfb for the picture):
   xvfb-run -a pvbatch scripts/paraview-check.py RUN.xmf [TOP_VIEW.png]
Checks, for the first and the last snapshot: the reader's time steps are the file's snapshot
times, every particle is a point, the arrays are there with their components, and the positions
and radii ParaView reads are the file's (read through python/tumbler_io.py: h5py, every digit;
Debian's python3-h5py, which pvbatch's Python imports). Draws the last snapshot seen along
gravity, coloured by species, sized by radius. Exits 1 naming the first mismatch.
"""
import os
import re
import sys

from paraview import servermanager as sm
from paraview.simple import ColorBy, GetActiveViewOrCreate, SaveScreenshot, Show, XDMFReader

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import tumbler_io as tio  # noqa: E402


def fail(msg):
    print("paraview-check: FAIL:", msg)
    sys.exit(1)


def h5_values(h5, path):
    """The values of the snapshot dataset /snapshots/<name>/<field> as Python floats, read through
    tumbler_io (any file, finished or not, without HDF5's file lock, as h5dump was run before)."""
    _, group, name, field = path.split("/")
    names = [n for n, _ in tio.snapshot_times(h5, allow_partial=True)]
    if group != "snapshots" or name not in names:
        fail(f"{h5} has no {path}")
    (snap,) = tio.read_snapshots(h5, which=[names.index(name)], allow_partial=True)
    if field not in snap.fields:
        fail(f"{h5} has no {path}")
    return snap.fields[field].values.astype(float).tolist()


def main():
    xmf = sys.argv[1]
    picture = sys.argv[2] if len(sys.argv) > 2 else None
    xml = open(xmf).read()
    groups = re.findall(r'Format="HDF">([^:]+):/snapshots/(\w+)/x<', xml)
    times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', xml)]
    if not groups or len(groups) != len(times):
        fail("no snapshots in " + xmf)
    h5 = os.path.join(os.path.dirname(xmf), groups[0][0])
    reader = XDMFReader(FileNames=[xmf])
    reader.UpdatePipelineInformation()
    steps = list(reader.TimestepValues) if len(times) > 1 else [times[0]]
    if len(steps) != len(times) or any(abs(a - b) > 1e-9 * max(1.0, abs(b)) for a, b in zip(steps, times)):
        fail(f"ParaView's time steps {steps} are not the file's {times}")
    for k in sorted({0, len(times) - 1}):
        reader.UpdatePipeline(times[k])
        data = sm.Fetch(reader)
        group = "/snapshots/" + groups[k][1]
        x = h5_values(h5, group + "/x")
        if data.GetNumberOfPoints() != len(x):
            fail(f"{group}: ParaView reads {data.GetNumberOfPoints()} points, the file holds {len(x)} particles")
        pd = data.GetPointData()
        for name, comps in (("radius", 1), ("species", 1), ("velocity", 3), ("angular_velocity", 3)):
            a = pd.GetArray(name)
            if a is None or a.GetNumberOfComponents() != comps:
                fail(f"{group}: array {name} with {comps} component(s) missing")
        radius = h5_values(h5, group + "/radius")
        for i in range(0, len(x), max(1, len(x) // 97)):  # about a hundred particles, both ends
            px = data.GetPoint(i)[0]
            pr = pd.GetArray("radius").GetValue(i)
            if px != x[i] or pr != radius[i]:
                fail(f"{group}: particle {i} reads x = {px}, r = {pr}; the file has {x[i]}, {radius[i]}")
        print(f"paraview-check: t = {times[k]:g} s: {len(x)} points, arrays radius, species, velocity, "
              f"angular_velocity; x and r of particles read as in {os.path.basename(h5)}")
    if picture:
        view = GetActiveViewOrCreate("RenderView")
        view.ViewSize = [640, 480]
        view.ViewTime = times[-1]
        shown = Show(reader, view)
        shown.SetRepresentationType("Point Gaussian")
        shown.GaussianRadius = 1.0  # times the radius array
        shown.ScaleByArray = 1
        shown.SetScaleArray = ["POINTS", "radius"]
        ColorBy(shown, ("POINTS", "species"))
        view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, 0, 1], [0, 0, 0], [0, 1, 0]
        view.ResetCamera()
        SaveScreenshot(picture, view, ImageResolution=[640, 480])
        print(f"paraview-check: t = {times[-1]:g} s seen along gravity in {picture}")
    print("paraview-check: ok")


main()
