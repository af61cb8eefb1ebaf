"""VTK's reading of lepp's tetrahedral .vtu and .vtk files, for tests/tet_formats.rs.

For each file in argv[1:]: reads it with vtkXMLUnstructuredGridReader (.vtu)
or vtkUnstructuredGridReader (.vtk) and prints
  "grid <points> <cells>"
then a line "p <x> <y> <z> <height>" per point (the point array "height"),
then a line "c <type> <region> <quality> <point ids...>" per cell (the cell
arrays "region" and "quality"). Reals as %.17g, which gives doubles back
exactly. With "--rewrite" first, instead writes each file again as VTK
writes it: <path>-u32.vtu (inline binary, UInt32 headers), <path>-zlib.vtu
(inline binary, zlib, UInt64 headers), <path>-raw.vtu and <path>-rawz.vtu
(raw appended data, UInt32 headers; zlib, UInt64 headers) and
<path>-vtk9.vtk (legacy ASCII, the 5.1 layout). Run with /usr/bin/python3 (Debian's python3-vtk9).
"""
import sys

from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader, vtkUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter


def read(path):
    if path.endswith(".vtu"):
        reader = vtkXMLUnstructuredGridReader()
    else:
        reader = vtkUnstructuredGridReader()
        reader.ReadAllScalarsOn()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise SystemExit("VTK failed to read %s" % path)
    return reader.GetOutput()


def rewrite(path):
    grid = read(path)
    for suffix, header, zlib, appended in [("-u32.vtu", 32, False, False), ("-zlib.vtu", 64, True, False),
                                           ("-raw.vtu", 32, False, True), ("-rawz.vtu", 64, True, True)]:
        w = vtkXMLUnstructuredGridWriter()
        w.SetInputData(grid)
        w.SetFileName(path + suffix)
        if appended:
            w.SetDataModeToAppended()
            w.SetEncodeAppendedData(False)
        else:
            w.SetDataModeToBinary()
        if header == 32:
            w.SetHeaderTypeToUInt32()
        else:
            w.SetHeaderTypeToUInt64()
        if zlib:
            w.SetCompressorTypeToZLib()
        else:
            w.SetCompressorTypeToNone()
        if w.Write() != 1:
            raise SystemExit("VTK failed to write %s%s" % (path, suffix))
    w = vtkUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path + "-vtk9.vtk")
    w.SetFileTypeToASCII()
    if w.Write() != 1:
        raise SystemExit("VTK failed to write %s-vtk9.vtk" % path)


def main():
    if sys.argv[1] == "--rewrite":
        for path in sys.argv[2:]:
            rewrite(path)
        return
    out = sys.stdout
    for path in sys.argv[1:]:
        grid = read(path)
        n, m = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
        out.write("grid %d %d\n" % (n, m))
        height = grid.GetPointData().GetArray("height")
        region = grid.GetCellData().GetArray("region")
        quality = grid.GetCellData().GetArray("quality")
        if height is None or region is None or quality is None:
            raise SystemExit("%s: missing array height, region or quality" % path)
        for i in range(n):
            x, y, z = grid.GetPoint(i)
            out.write("p %.17g %.17g %.17g %.17g\n" % (x, y, z, height.GetTuple1(i)))
        for c in range(m):
            cell = grid.GetCell(c)
            ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
            out.write("c %d %d %.17g %s\n" % (grid.GetCellType(c), region.GetTuple1(c), quality.GetTuple1(c),
                                             " ".join(map(str, ids))))


if __name__ == "__main__":
    main()
