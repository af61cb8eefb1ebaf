"""Reference values from VTK's vtkMeshQuality for lepp's tetrahedron cross-check.

Reads tetrahedra from argv[1], one per line: "x0 y0 z0 x1 y1 z1 x2 y2 z2 x3 y3 z3".
Prints one line per tetrahedron, in input order, with VTK's
MinAngle RadiusRatio AspectRatio EdgeRatio ScaledJacobian AspectFrobenius
AspectGamma Shape Volume as %.17g. Run with /usr/bin/python3 (Debian's python3-vtk9).
"""
import sys

from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkUnstructuredGrid
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality

MEASURES = [
    "MinAngle", "RadiusRatio", "AspectRatio", "EdgeRatio", "ScaledJacobian",
    "AspectFrobenius", "AspectGamma", "Shape", "Volume",
]


def main():
    points = vtkPoints()
    points.SetDataTypeToDouble()
    grid = vtkUnstructuredGrid()
    rows = []
    with open(sys.argv[1]) as f:
        for line in f:
            v = [float(s) for s in line.split()]
            if v:
                rows.append(v)
    grid.Allocate(len(rows))
    for v in rows:
        base = points.GetNumberOfPoints()
        for k in range(4):
            points.InsertNextPoint(v[3 * k], v[3 * k + 1], v[3 * k + 2])
        grid.InsertNextCell(VTK_TETRA, 4, [base, base + 1, base + 2, base + 3])
    grid.SetPoints(points)

    columns = []
    for name in MEASURES:
        q = vtkMeshQuality()
        q.SetInputData(grid)
        getattr(q, "SetTetQualityMeasureTo" + name)()
        q.Update()
        arr = q.GetOutput().GetCellData().GetArray("Quality")
        columns.append([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
    out = sys.stdout
    for i in range(grid.GetNumberOfCells()):
        out.write(" ".join("%.17g" % c[i] for c in columns) + "\n")


if __name__ == "__main__":
    main()
