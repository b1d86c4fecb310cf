"""Opens a particle file's XDMF sidecar with ParaView (pvpython) and checks
what ParaView sees: the point count (with the reader ParaView picks for the
file and with the XDMF (2) reader), the kind/id/group arrays, and how many
points are boundary (kind 1) and fluid (kind 0). The XDMF (2) reader must
also make one vertex cell per particle, or nothing would be drawn.

    pvpython pv_point_count.py FILE.h5.xmf TOTAL BOUNDARY FLUID
"""
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile, UpdatePipeline, XDMFReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def fail(msg):
    print("pv_point_count: FAIL: " + msg)
    sys.exit(1)


def main():
    if len(sys.argv) != 5:
        fail("usage: pv_point_count.py FILE.xmf TOTAL BOUNDARY FLUID")
    path, total, boundary, fluid = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    reader = OpenDataFile(path)
    if reader is None:
        fail("ParaView has no reader for " + path)
    UpdatePipeline(proxy=reader)
    n = reader.GetDataInformation().GetNumberOfPoints()
    print("pv_point_count: %s: %d points (reader %s)" % (path, n, reader.GetXMLName()))
    if n != total:
        fail("ParaView reads %d points, expected %d" % (n, total))
    xdmf2 = XDMFReader(FileNames=[path])
    UpdatePipeline(proxy=xdmf2)
    info2 = xdmf2.GetDataInformation()
    if info2.GetNumberOfPoints() != total or info2.GetNumberOfCells() != total:
        fail("XDMFReader: %d points, %d cells; expected %d of each"
             % (info2.GetNumberOfPoints(), info2.GetNumberOfCells(), total))
    data = servermanager.Fetch(reader)
    # XDMF readers may hand back a composite data set; take its one block.
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        data = it.GetCurrentDataObject()
    pd = data.GetPointData()
    for name in ("kind", "id", "group"):
        if pd.GetArray(name) is None:
            fail("point array '%s' missing" % name)
    kind = vtk_to_numpy(pd.GetArray("kind"))
    nb, nf = int((kind == 1).sum()), int((kind == 0).sum())
    if nb != boundary or nf != fluid:
        fail("kind counts: %d boundary, %d fluid; expected %d and %d" % (nb, nf, boundary, fluid))
    ids = vtk_to_numpy(pd.GetArray("id"))
    if len(set(ids.tolist())) != n:
        fail("ids are not unique")
    print("pv_point_count: OK: %d boundary + %d fluid" % (nb, nf))


main()
