"""Loads the snapshots of `sandfish run` with VTK's own readers (the ones ParaView uses) and
with meshio, and checks them against each other and against the run's time index and pile file.

    python3 check_files.py ASCII_OUT BINARY_OUT

ASCII_OUT holds a run with the default `vtk_format = "ascii"`, BINARY_OUT one with
`vtk_format = "binary"` (see README.md). Prints one line per check; exits 1 if any fails.
"""

import json
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

FAILURES = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def point_arrays(data):
    pd = data.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def check_binary(out):
    entries = ET.parse(out / "particles.pvd").getroot().find("Collection").findall("DataSet")
    times = [float(e.get("timestep")) for e in entries]
    check(len(entries) > 0 and times == sorted(times), f"particles.pvd: {len(entries)} data sets, times increasing {times}")
    last = None
    for e in entries:
        path = out / e.get("file")
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        grid = reader.GetOutput()
        n = grid.GetNumberOfPoints()
        arrays = point_arrays(grid)
        tv = vtk_to_numpy(grid.GetFieldData().GetArray("TimeValue"))[0]
        names = sorted(arrays)
        check(n > 0 and grid.GetNumberOfCells() == n and tv == float(e.get("timestep")),
              f"VTK {path.name}: {n} points, {grid.GetNumberOfCells()} vertex cells, TimeValue {tv} = pvd time, arrays {names}")
        mesh = meshio.read(path)
        same = np.array_equal(mesh.points, vtk_to_numpy(grid.GetPoints().GetData())) and all(
            np.array_equal(mesh.point_data[k].reshape(v.shape), v) for k, v in arrays.items())
        check(same and mesh.cells[0].type == "vertex",
              f"meshio {path.name}: {len(mesh.points)} points, cells {mesh.cells[0].type}, every point array equal to VTK's")
        last = (mesh.points, arrays)
    pile = np.loadtxt(out / "pile.csv", delimiter=",", skiprows=1)
    check(np.array_equal(pile[:, :3], last[0]) and np.array_equal(pile[:, 3], last[1]["radius_m"]),
          f"pile.csv: {len(pile)} spheres equal to the last snapshot's points and radius_m")
    spin = np.linalg.norm(last[1]["angular_velocity_rad_s"], axis=1)
    contacts = last[1]["contact_count"]
    print(f"      last snapshot: |angular velocity| max {spin.max():.4g} rad/s, contacts per particle "
          f"mean {contacts.mean():.3g}, max {contacts.max():.0f}")
    walls = ET.parse(out / "walls.pvd").getroot().find("Collection").findall("DataSet")
    check([float(e.get("timestep")) for e in walls] == times, "walls.pvd: the same times as particles.pvd")
    tops = []
    for e in walls:
        path = out / e.get("file")
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        grid = reader.GetOutput()
        mesh = meshio.read(path)
        tri = mesh.cells_dict.get("triangle")
        wall = mesh.cell_data["wall"][0].reshape(-1)
        check(tri is not None and len(tri) == grid.GetNumberOfCells()
              and np.array_equal(mesh.points, vtk_to_numpy(grid.GetPoints().GetData())),
              f"VTK and meshio {path.name}: {grid.GetNumberOfPoints()} points, {len(tri)} triangles, walls {sorted(set(wall.astype(int)))}")
        tops.append(mesh.points[np.unique(tri[wall == 1])][:, 2].max())
    lift = np.diff(tops)
    print(f"      tube top z per frame: {[f'{t:.6f}' for t in tops]} m (lift per frame {lift.mean():.3g} m)")


def legacy_reader(path):
    """VTK's legacy reader with every SCALARS and VECTORS block read (as ParaView's legacy
    reader does); by default VTK keeps only the first of each."""
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(str(path))
    reader.ReadAllScalarsOn()
    reader.ReadAllVectorsOn()
    reader.Update()
    return reader


def check_ascii(out):
    series = json.loads((out / "particles.vtk.series").read_text())
    files = series["files"]
    check(series["file-series-version"] == "1.0" and len(files) > 0,
          f"particles.vtk.series: {len(files)} files")
    for f in files:
        path = out / f["name"]
        reader = legacy_reader(path)
        poly = reader.GetOutput()
        title = reader.GetHeader()
        t = float(re.search(r"t = (\S+) s", title).group(1))
        arrays = sorted(point_arrays(poly))
        check(poly.GetNumberOfPoints() > 0 and t == f["time"],
              f"VTK legacy {path.name}: {poly.GetNumberOfPoints()} points, title time {t} = series time, arrays {arrays}")
    for name in ["walls.vtk.series"]:
        wall_files = json.loads((out / name).read_text())["files"]
        check([w["time"] for w in wall_files] == [f["time"] for f in files], f"{name}: the same times")
        reader = legacy_reader(out / wall_files[-1]["name"])
        check(reader.GetOutput().GetNumberOfPolys() > 0, f"VTK legacy {wall_files[-1]['name']}: {reader.GetOutput().GetNumberOfPolys()} triangles")
    try:
        meshio.read(out / files[0]["name"])
        print("      meshio reads the legacy POLYDATA file")
    except BaseException as e:  # meshio reads no legacy POLYDATA; recorded, not a failure
        print(f"      meshio on the legacy file: {type(e).__name__} {e}")


def main():
    ascii_out, binary_out = map(Path, sys.argv[1:3])
    print(f"meshio {meshio.__version__}, VTK {vtk.vtkVersion.GetVTKVersion()}")
    print(f"== binary ({binary_out})")
    check_binary(binary_out)
    print(f"== ascii ({ascii_out})")
    check_ascii(ascii_out)
    print(f"{len(FAILURES)} failures")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
