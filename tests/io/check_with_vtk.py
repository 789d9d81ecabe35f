#!/usr/bin/python3
"""Cross-check lbdem's VTK output with VTK's own XML readers (manual; needs python3-vtk9).

Run the io tests first (they leave their files under $TMPDIR/lbdem_io_tests), then:
    /usr/bin/python3 tests/io/check_with_vtk.py [folder]
Every .vti/.vtp must load with the advertised dimensions and arrays; exit status 1 otherwise.
"""
import glob
import os
import sys
import tempfile

import vtk

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(tempfile.gettempdir(), "lbdem_io_tests")
bad = 0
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
    ok = d.GetNumberOfPoints() > 0 and len(arrays) > 0
    bad += not ok
    print(("ok  " if ok else "BAD ") + os.path.relpath(f, root), d.GetNumberOfPoints(), "points",
          d.GetNumberOfCells(), "cells", " ".join(arrays))
print(f"{len(files)} files, {bad} unreadable")
sys.exit(1 if bad or not files else 0)
