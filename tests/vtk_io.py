"""VTK's side of tests/vtk_io.rs. Run with /usr/bin/python3 (Debian's python3-vtk9).

  vtk_io.py check FILE...    read each .vtu with vtkXMLUnstructuredGridReader
                             (.vtk with vtkDataSetReader) and print
      mesh <points> <cells>
      celltypes <distinct VTK cell types>
      cellarray <name> <components> <tuples>     (one line per cell array)
      pointarray <name> <components> <tuples>    (one line per point array)
      region|edge_markers|parent <values>        (those cell arrays, if present)
      points <x y z ...>                         (%.17g)
      cells <i j k ...>                          (connectivity)
  vtk_io.py rewrite IN.vtu DIR   read lepp's file and write it again with
                             VTK's own writers: DIR/vtk-ascii.vtu
                             (vtkXMLUnstructuredGridWriter, ASCII),
                             DIR/vtk-binary.vtu and DIR/vtk-zlib.vtu (inline
                             binary, raw and zlib, UInt64 headers),
                             DIR/vtk-binary32.vtu (zlib, UInt32 headers) and
                             DIR/vtk-ugrid.vtk (vtkUnstructuredGridWriter)
  vtk_io.py make DIR         a triangle mesh made by VTK (vtkPlaneSource +
                             vtkTriangleFilter, a "region" cell array),
                             written as DIR/made.vtu (ASCII), DIR/made-ugrid.vtk
                             and DIR/made-poly.vtk (vtkPolyDataWriter); prints
                             it as "check" does.
"""
import sys

from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkFiltersCore import vtkAppendFilter, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkPlaneSource
from vtkmodules.vtkIOLegacy import vtkDataSetReader, vtkPolyDataWriter, vtkUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter


def read(path):
    reader = vtkDataSetReader() if path.endswith(".vtk") else vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    if path.endswith(".vtk"):
        reader.ReadAllScalarsOn()
        reader.ReadAllFieldsOn()
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise SystemExit("VTK failed to read %s" % path)
    return reader.GetOutput()


def show(grid):
    out = sys.stdout
    n = grid.GetNumberOfCells()
    out.write("mesh %d %d\n" % (grid.GetNumberOfPoints(), n))
    out.write("celltypes %s\n" % " ".join(str(t) for t in sorted({grid.GetCellType(i) for i in range(n)})))
    for kind, data in (("cellarray", grid.GetCellData()), ("pointarray", grid.GetPointData())):
        for k in range(data.GetNumberOfArrays()):
            a = data.GetArray(k)
            out.write("%s %s %d %d\n" % (kind, a.GetName(), a.GetNumberOfComponents(), a.GetNumberOfTuples()))
    for name in ("region", "edge_markers", "parent"):
        a = grid.GetCellData().GetArray(name)
        if a is not None:
            c = a.GetNumberOfComponents()
            vals = [a.GetComponent(i, j) for i in range(a.GetNumberOfTuples()) for j in range(c)]
            out.write("%s %s\n" % (name, " ".join("%d" % v for v in vals)))
    pts = grid.GetPoints()
    out.write("points %s\n" % " ".join("%.17g" % x for i in range(grid.GetNumberOfPoints()) for x in pts.GetPoint(i)))
    cells = []
    for i in range(n):
        ids = grid.GetCell(i).GetPointIds()
        cells.extend(ids.GetId(j) for j in range(ids.GetNumberOfIds()))
    out.write("cells %s\n" % " ".join(str(c) for c in cells))


def main():
    mode = sys.argv[1]
    if mode == "check":
        for path in sys.argv[2:]:
            show(read(path))
    elif mode == "rewrite":
        grid = read(sys.argv[2])
        d = sys.argv[3]
        w = vtkXMLUnstructuredGridWriter()
        w.SetFileName(d + "/vtk-ascii.vtu")
        w.SetInputData(grid)
        w.SetDataModeToAscii()
        w.Write()
        for name, zlib, header64 in (("binary", False, True), ("zlib", True, True), ("binary32", True, False)):
            w = vtkXMLUnstructuredGridWriter()
            w.SetFileName(d + "/vtk-%s.vtu" % name)
            w.SetInputData(grid)
            w.SetDataModeToBinary()
            if zlib:
                w.SetCompressorTypeToZLib()
            else:
                w.SetCompressorTypeToNone()
            if header64:
                w.SetHeaderTypeToUInt64()
            else:
                w.SetHeaderTypeToUInt32()
            w.Write()
        w = vtkUnstructuredGridWriter()
        w.SetFileName(d + "/vtk-ugrid.vtk")
        w.SetInputData(grid)
        w.Write()
    elif mode == "make":
        d = sys.argv[2]
        plane = vtkPlaneSource()
        plane.SetOrigin(0.0, 0.0, 0.0)
        plane.SetPoint1(2.0, 0.0, 0.0)
        plane.SetPoint2(0.0, 1.0, 0.0)
        plane.SetResolution(7, 5)
        tri = vtkTriangleFilter()
        tri.SetInputConnection(plane.GetOutputPort())
        tri.Update()
        poly = tri.GetOutput()
        region = vtkIntArray()
        region.SetName("region")
        for i in range(poly.GetNumberOfCells()):
            region.InsertNextValue(i % 3 + 1)
        poly.GetCellData().AddArray(region)
        w = vtkPolyDataWriter()
        w.SetFileName(d + "/made-poly.vtk")
        w.SetInputData(poly)
        w.Write()
        append = vtkAppendFilter()
        append.AddInputData(poly)
        append.Update()
        grid = append.GetOutput()
        w = vtkXMLUnstructuredGridWriter()
        w.SetFileName(d + "/made.vtu")
        w.SetInputData(grid)
        w.SetDataModeToAscii()
        w.Write()
        w = vtkUnstructuredGridWriter()
        w.SetFileName(d + "/made-ugrid.vtk")
        w.SetInputData(grid)
        w.Write()
        show(grid)
    else:
        raise SystemExit("unknown mode " + mode)


if __name__ == "__main__":
    main()
