"""Reference values from VTK's vtkMeshQuality for lepp's cross-check.

Reads triangles from argv[1], one per line: "x0 y0 x1 y1 x2 y2" (z = 0).
Prints one line per triangle, in input order, with VTK's
MinAngle MaxAngle AspectRatio RadiusRatio EdgeRatio Shape ScaledJacobian Area
as %.17g. Run with /usr/bin/python3 (Debian's python3-vtk9).
"""
import sys

from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality

MEASURES = [
    "MinAngle", "MaxAngle", "AspectRatio", "RadiusRatio",
    "EdgeRatio", "Shape", "ScaledJacobian", "Area",
]


def main():
    points = vtkPoints()
    points.SetDataTypeToDouble()
    cells = vtkCellArray()
    with open(sys.argv[1]) as f:
        for line in f:
            v = [float(s) for s in line.split()]
            if not v:
                continue
            base = points.GetNumberOfPoints()
            for k in range(3):
                points.InsertNextPoint(v[2 * k], v[2 * k + 1], 0.0)
            cells.InsertNextCell(3, [base, base + 1, base + 2])
    poly = vtkPolyData()
    poly.SetPoints(points)
    poly.SetPolys(cells)

    columns = []
    for name in MEASURES:
        q = vtkMeshQuality()
        q.SetInputData(poly)
        getattr(q, "SetTriangleQualityMeasureTo" + name)()
        q.Update()
        arr = q.GetOutput().GetCellData().GetArray("Quality")
        columns.append([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
    out = sys.stdout
    for i in range(poly.GetNumberOfCells()):
        out.write(" ".join("%.17g" % c[i] for c in columns) + "\n")


if __name__ == "__main__":
    main()
