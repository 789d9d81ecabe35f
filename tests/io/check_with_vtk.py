#!/usr/bin/python3
"""Load lbdem's VTK output with VTK's own XML readers (needs Debian's python3-vtk9).

    /usr/bin/python3 tests/io/check_with_vtk.py [folder]

Every .vti/.vtp under the folder (default: $TMPDIR/lbdem_io_tests, left by io_tests) must load
with points and arrays. Files named like io_vtk_samples' output (sample_*,
series.pvd) are also checked value by value. Exit status 1 on any problem.
"""
import glob
import os
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(tempfile.gettempdir(), "lbdem_io_tests")
problems = []


def values(array):
    n = array.GetNumberOfTuples() * array.GetNumberOfComponents()
    return [array.GetValue(i) for i in range(n)]


def expect(cond, what):
    if not cond:
        problems.append(what)


def check_sample(name, d):
    pd, cd = d.GetPointData(), d.GetCellData()
    if name.startswith("sample_grid_"):
        expect(d.GetDimensions() == (5, 4, 3), f"{name}: dimensions {d.GetDimensions()}")
        expect(abs(d.GetSpacing()[0] - 0.1) < 1e-15, f"{name}: spacing {d.GetSpacing()}")
        rho = values(pd.GetArray("density"))
        expect(all(abs(r - (1 + 0.001 * i)) < 1e-15 for i, r in enumerate(rho)), f"{name}: density")
        vel = pd.GetArray("velocity")
        expect(vel.GetNumberOfComponents() == 3 and vel.GetNumberOfTuples() == 60, f"{name}: velocity")
        expect(abs(vel.GetComponent(7, 0) - 0.01 * (7 % 5)) < 1e-15, f"{name}: velocity[7].x")
        expect(abs(vel.GetComponent(7, 1) + 0.02) < 1e-15, f"{name}: velocity[7].y")
        p = cd.GetArray("pressure")
        expect(p is not None and p.GetNumberOfTuples() == 24 and p.GetValue(3) == 2.5,
               f"{name}: cell pressure")
        expect(pd.GetScalars().GetName() == "density", f"{name}: active scalars")
        expect(pd.GetVectors().GetName() == "velocity", f"{name}: active vectors")
    elif name.startswith("sample_flat_"):
        expect(d.GetDimensions() == (6, 5, 1), f"{name}: dimensions {d.GetDimensions()}")
        expect(d.GetNumberOfCells() == 20, f"{name}: {d.GetNumberOfCells()} cells")
        expect(cd.GetArray("velocity").GetComponent(19, 2) == 0.0, f"{name}: padded z")
    elif name.startswith("sample_particles_"):
        expect(d.GetNumberOfPoints() == 3 and d.GetNumberOfVerts() == 3, f"{name}: points/verts")
        expect(d.GetPoint(1) == (0.1, 0.0, 0.05), f"{name}: point 1 = {d.GetPoint(1)}")
        expect(values(pd.GetArray("id")) == [7, 8, 9], f"{name}: ids")
        expect(values(pd.GetArray("radius")) == [0.01, 0.012, 0.011], f"{name}: radii")


files = sorted(glob.glob(os.path.join(root, "**", "*.vt[ip]"), recursive=True))
for f in files:
    reader = vtk.vtkXMLImageDataReader() if f.endswith(".vti") else vtk.vtkXMLPolyDataReader()
    reader.SetFileName(f)
    reader.Update()
    d = reader.GetOutput()
    arrays = []
    for data in (d.GetPointData(), d.GetCellData()):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetArray(i)
            arrays.append(f"{a.GetName()}[{a.GetNumberOfTuples()}x{a.GetNumberOfComponents()}]")
    expect(d.GetNumberOfPoints() > 0 and arrays, f"{f}: nothing read")
    check_sample(os.path.basename(f), d)
    print(os.path.relpath(f, root), d.GetNumberOfPoints(), "points", d.GetNumberOfCells(), "cells",
          " ".join(arrays))
for pvd in glob.glob(os.path.join(root, "**", "series.pvd"), recursive=True):  # samples only
    for ds in ET.parse(pvd).getroot().iter("DataSet"):
        target = os.path.join(os.path.dirname(pvd), ds.get("file"))
        expect(os.path.exists(target), f"{pvd}: missing {ds.get('file')}")
        float(ds.get("timestep"))
expect(files, f"no VTK files under {root}")
print(f"{len(files)} files, {len(problems)} problems")
for p in problems:
    print("PROBLEM:", p)
sys.exit(1 if problems else 0)
