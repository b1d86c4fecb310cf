"""Opens a particle file's XDMF sidecar (or a run's snapshots.xmf) with
ParaView (pvpython) and checks what each of its XDMF readers sees: the
Xdmf3ReaderS and Xdmf3ReaderT that ParaView offers first for a .xmf, and the
legacy XDMFReader. For every reader (and every time step of a series):

- the point count;
- the cells: as many as points, each a vertex (or poly-vertex) cell, every
  point in exactly one of them (without cells ParaView draws nothing);
- the point arrays kind, id, group (and velocity, density, pressure with
  --solver-fields), one value per point;
- how many points are boundary (kind 1) and fluid (kind 0); ids unique.

With --steps K the file must be a time series of K steps at increasing times,
and the first and last steps must differ (each step is its own file). With
--normals the point array `normal` (the boundary normals of particle schema
2, a 3-component vector ParaView can draw with the Glyph filter) must be
there: zero on fluid points, non-zero on boundary points.

    pvpython pv_point_count.py FILE.xmf TOTAL BOUNDARY FLUID [--steps K] [--solver-fields] [--normals]
"""
import os
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Delete, OpenDataFile, UpdatePipeline, Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader
from vtkmodules.util.numpy_support import vtk_to_numpy

VERTEX, POLY_VERTEX = 1, 2  # VTK cell types


def fail(msg):
    print("pv_point_count: FAIL: " + msg)
    sys.exit(1)


def leaf(data):
    """XDMF readers may hand back a composite data set; take its one block."""
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        data = it.GetCurrentDataObject()
    return data


def check_step(what, data, total, boundary, fluid, names):
    n = data.GetNumberOfPoints()
    if n != total:
        fail("%s: %d points, expected %d" % (what, n, total))
    ncells = data.GetNumberOfCells()
    if ncells != total:
        fail("%s: %d cells for %d points; expected one vertex cell per point" % (what, ncells, total))
    types = set(vtk_to_numpy(data.GetCellTypesArray()).tolist())
    if not types <= {VERTEX, POLY_VERTEX}:
        fail("%s: cells of VTK types %s, expected vertex cells" % (what, sorted(types)))
    conn = np.sort(vtk_to_numpy(data.GetCells().GetConnectivityArray()))
    if len(conn) != total or not np.array_equal(conn, np.arange(total)):
        fail("%s: the cells do not hold every point exactly once (%d point references)" % (what, len(conn)))
    pd = data.GetPointData()
    for name in names:
        a = pd.GetArray(name)
        if a is None:
            fail("%s: point array '%s' missing" % (what, name))
        if a.GetNumberOfTuples() != total:
            fail("%s: point array '%s' has %d values" % (what, name, a.GetNumberOfTuples()))
    kind = vtk_to_numpy(pd.GetArray("kind"))
    nb, nf = int((kind == 1).sum()), int((kind == 0).sum())
    if nb != boundary or nf != fluid:
        fail("%s: kind counts: %d boundary, %d fluid; expected %d and %d" % (what, nb, nf, boundary, fluid))
    if len(np.unique(vtk_to_numpy(pd.GetArray("id")))) != total:
        fail("%s: ids are not unique" % what)
    if "normal" in names:
        a = pd.GetArray("normal")
        if a.GetNumberOfComponents() != 3:
            fail("%s: point array 'normal' has %d components, expected 3" % (what, a.GetNumberOfComponents()))
        nrm = np.linalg.norm(vtk_to_numpy(a), axis=1)
        if np.any(nrm[kind == 0] != 0) or np.any(nrm[kind == 1] <= 0):
            fail("%s: normals: %d fluid points with one, %d boundary points without" %
                 (what, int((nrm[kind == 0] != 0).sum()), int((nrm[kind == 1] <= 0).sum())))
    moving = pd.GetArray("velocity")
    return vtk_to_numpy(moving if moving is not None else data.GetPoints().GetData()).copy()


def check_reader(label, reader, total, boundary, fluid, steps, names):
    UpdatePipeline(proxy=reader)
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    if steps:
        if len(times) != steps or any(b <= a for a, b in zip(times, times[1:])):
            fail("%s: time steps %s, expected %d increasing" % (label, times, steps))
    elif len(times) > 1:
        fail("%s: %d time steps in a single file" % (label, len(times)))
    states = []
    for t in (times if steps else [None]):
        if t is not None:
            reader.UpdatePipeline(t)  # (simple.UpdatePipeline(time=0) would not pass t = 0 on)
        what = label if t is None else "%s at t = %g" % (label, t)
        states.append(check_step(what, leaf(servermanager.Fetch(reader)), total, boundary, fluid, names))
    if steps and steps > 1 and np.array_equal(states[0], states[-1]):
        fail("%s: the first and last steps are the same data" % label)
    print("pv_point_count: %s: %d points, %d vertex cells, arrays %s%s" %
          (label, total, total, ", ".join(names), ", %d steps" % len(times) if steps else ""))


def main():
    args = sys.argv[1:]
    steps, names = 0, ["kind", "id", "group"]
    if "--solver-fields" in args:
        args.remove("--solver-fields")
        names += ["velocity", "density", "pressure"]
    if "--normals" in args:
        args.remove("--normals")
        names += ["normal"]
    if "--steps" in args:
        i = args.index("--steps")
        steps = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 4:
        fail("usage: pv_point_count.py FILE.xmf TOTAL BOUNDARY FLUID [--steps K] [--solver-fields] [--normals]")
    # The Xdmf3 readers resolve the HDF5 names against the .xmf's folder only
    # when the path has one.
    path = os.path.abspath(args[0])
    total, boundary, fluid = int(args[1]), int(args[2]), int(args[3])
    readers = [("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[path])),
               ("Xdmf3ReaderT", lambda: Xdmf3ReaderT(FileName=[path])),
               ("XDMFReader", lambda: XDMFReader(FileNames=[path]))]
    for label, make in readers:
        reader = make()
        check_reader(label, reader, total, boundary, fluid, steps, names)
        Delete(reader)
    default = OpenDataFile(path)
    if default is None:
        fail("ParaView has no reader for " + path)
    print("pv_point_count: OK (ParaView's own pick for the file: %s)" % default.GetXMLName())


main()
