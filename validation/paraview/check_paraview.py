"""Opens the time indices of `sandfish run` in ParaView itself (run with `pvbatch`) and checks
what ParaView's readers report: the snapshot times, the arrays and the sizes.

    QT_QPA_PLATFORM=offscreen pvbatch check_paraview.py ASCII_OUT BINARY_OUT

Prints one line per check; exits 1 if any fails.
"""

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from paraview import servermanager
from paraview.simple import GetParaViewVersion, OpenDataFile

FAILURES = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def open_series(path, times, point_arrays, cell_kind):
    reader = OpenDataFile(str(path))
    got = list(reader.TimestepValues)
    check(got == times, f"{path.name}: {type(reader).__name__}, {len(got)} times equal to the index file's")
    reader.UpdatePipeline(got[-1])
    data = servermanager.Fetch(reader)
    pd = data.GetPointData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    cd = data.GetCellData()
    cells = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
    check(set(point_arrays) <= set(names),
          f"{path.name} at t = {got[-1]}: {data.GetNumberOfPoints()} points, "
          f"{data.GetNumberOfCells()} {cell_kind} cells, point arrays {names}, cell arrays {cells}")
    return data


def main():
    ascii_out, binary_out = map(Path, sys.argv[1:3])
    print(f"ParaView {GetParaViewVersion()}")
    legacy = ["radius_m", "id", "velocity_m_s", "force_n"]
    binary = legacy + ["angular_velocity_rad_s", "contact_count"]
    for name, arrays, kind in [("particles.pvd", binary, "vertex"), ("walls.pvd", [], "triangle")]:
        path = binary_out / name
        times = [float(e.get("timestep")) for e in ET.parse(path).getroot().iter("DataSet")]
        open_series(path, times, arrays, kind)
    for name, arrays, kind in [("particles.vtk.series", legacy, "vertex"), ("walls.vtk.series", [], "triangle")]:
        path = ascii_out / name
        times = [f["time"] for f in json.loads(path.read_text())["files"]]
        open_series(path, times, arrays, kind)
    print(f"{len(FAILURES)} failures")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
