"""VTK's reading of lepp's legacy .vtk files, for tests/vtk_mesh.rs.

For each file in argv[1:]: reads it with vtkPolyDataReader, and prints
  "mesh <points> <cells>"
then one line per cell, in cell order:
  <vtk MinAngle> <vtk MaxAngle> <vtk AspectRatio> <vtk RadiusRatio>
  <region> <parent> <min_angle> <max_angle> <aspect_ratio> <radius_ratio>
(the first four computed by vtkMeshQuality from the points VTK read, the
rest the cell data arrays as VTK read them back), then
  "summary <measure> <min> <mean> <max>"
for each of the four measures, from vtkMeshQuality's "Mesh Triangle Quality"
field data (min, average, max). Values as %.17g. Run with /usr/bin/python3
(Debian's python3-vtk9).
"""
import sys

from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOLegacy import vtkPolyDataReader

MEASURES = ["MinAngle", "MaxAngle", "AspectRatio", "RadiusRatio"]
ARRAYS = ["region", "parent", "min_angle", "max_angle", "aspect_ratio", "radius_ratio"]


def main():
    out = sys.stdout
    for path in sys.argv[1:]:
        reader = vtkPolyDataReader()
        reader.SetFileName(path)
        reader.ReadAllScalarsOn()
        reader.Update()
        if reader.GetErrorCode() != 0:
            raise SystemExit("vtkPolyDataReader failed on %s" % path)
        poly = reader.GetOutput()
        n = poly.GetNumberOfCells()
        out.write("mesh %d %d\n" % (poly.GetNumberOfPoints(), n))
        columns, summaries = [], []
        for name in MEASURES:
            q = vtkMeshQuality()
            q.SetInputData(poly)
            getattr(q, "SetTriangleQualityMeasureTo" + name)()
            q.Update()
            res = q.GetOutput()
            arr = res.GetCellData().GetArray("Quality")
            columns.append([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
            # Field data: min, average, max, variance, number of cells.
            s = res.GetFieldData().GetArray("Mesh Triangle Quality")
            summaries.append((name, s.GetComponent(0, 0), s.GetComponent(0, 1), s.GetComponent(0, 2)))
        cd = poly.GetCellData()
        for name in ARRAYS:
            arr = cd.GetArray(name)
            if arr is None:
                raise SystemExit("%s: no cell array %s" % (path, name))
            columns.append([arr.GetTuple1(i) for i in range(arr.GetNumberOfTuples())])
        for i in range(n):
            out.write(" ".join("%.17g" % c[i] for c in columns) + "\n")
        for name, lo, mean, hi in summaries:
            out.write("summary %s %.17g %.17g %.17g\n" % (name, lo, mean, hi))


if __name__ == "__main__":
    main()
