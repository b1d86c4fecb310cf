#!/usr/bin/python3
"""Writes a synthetic cmdsolve run folder for test_pictures.sh, in the layout
of plugins/solvers/sph/src/run.cpp (snapshots.xmf, snapshots/snap_NNNNNN.h5)
and the fields of cmd_schema/particle-file.md:

    make_test_run.py RUN_DIR

d0 = 0.5 m. Flat ground: 40 x 30 columns of 3 boundary layers, top layer at
z = 0 (so the solid surface is at z = d0/2, as in the particles writer, whose
fluid rests one d0 above the top boundary layer). One building (group 7,
5 x 5 columns, roof layer at z = 4). Fluid blocks of particles on the d0
lattice, layers at z = d0, 2 d0, ..., n d0: the water they stand for fills
z = d0/2 .. n d0 + d0/2, so its depth is H = n d0 and its volume the block

    snap_000000 (t = 0):   columns x 5..14, y 8..19, n = 6  -> H = 3.0 m,
                           block x 2.5..7.5, y 4..10, z 0.25..3.25
    snap_000001 (t = 0.5): columns x 5..24, y 8..19, n = 3  -> H = 1.5 m,
                           block x 2.5..12.5, y 4..10, z 0.25..1.75

Also writes max_depth.asc (a hazard grid, as later work may) into RUN_DIR.
The expected values are in test_pictures.sh, from this construction.
"""
import os
import sys

import h5py
import numpy as np

D0 = 0.5


def lattice(i0, i1, j0, j1, zs):
    """Particles at column centres ((i + 1/2) d0, (j + 1/2) d0) for i in [i0, i1), j in [j0, j1), at heights zs."""
    i, j, z = np.meshgrid(np.arange(i0, i1), np.arange(j0, j1), np.asarray(zs, dtype=float), indexing="ij")
    return np.column_stack([(i.ravel() + 0.5) * D0, (j.ravel() + 0.5) * D0, z.ravel()])


def boundary():
    ground = lattice(0, 40, 0, 30, [0.0, -D0, -2 * D0])
    # Building columns 30..34 x 10..14: layers from the roof (z = 4) down to
    # the ground's lowest layer; those above the ground level belong to it.
    bld = lattice(30, 35, 10, 15, np.arange(4.0, -2 * D0 - 1e-9, -D0))
    keep = ~((ground[:, 0] > 30 * D0) & (ground[:, 0] < 35 * D0) & (ground[:, 1] > 10 * D0) &
             (ground[:, 1] < 15 * D0))
    ground = ground[keep]
    gb = np.where(bld[:, 2] > 0 - D0 / 2, 7, 0)
    pos = np.vstack([ground, bld])
    group = np.r_[np.zeros(len(ground), dtype=np.int32), gb.astype(np.int32)]
    return pos, group


def write(path, fluid, time, step):
    bpos, bgroup = boundary()
    pos = np.vstack([bpos, fluid])
    n, nb = len(pos), len(bpos)
    kind = np.r_[np.ones(nb, dtype=np.uint8), np.zeros(len(fluid), dtype=np.uint8)]
    group = np.r_[bgroup, np.ones(len(fluid), dtype=np.int32)]
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "cmdhub particles"  # variable-length UTF-8, as core writes it
        f.attrs["schema_version"] = np.int32(1)
        f.attrs["d0"] = D0
        f.attrs["n0"] = np.int32(3)
        f.attrs["smoothing_length"] = 1.2 * D0
        f.attrs["crs_epsg"] = np.int32(0)
        f.attrs["time"] = float(time)
        f.attrs["step"] = np.int64(step)
        g = f.create_group("particles")
        g["position"] = pos
        g["kind"] = kind
        g["id"] = np.arange(n, dtype=np.uint64)
        g["group"] = group
        g["velocity"] = np.zeros((n, 3))
        g["density"] = np.full(n, 1000.0)
        g["pressure"] = np.zeros(n)
    return n


def main():
    run = sys.argv[1]
    os.makedirs(os.path.join(run, "snapshots"), exist_ok=True)
    blocks = [(0.0, 0, lattice(5, 15, 8, 20, D0 * np.arange(1, 7))),
              (0.5, 100, lattice(5, 25, 8, 20, D0 * np.arange(1, 4)))]
    grids = []
    for k, (t, step, fluid) in enumerate(blocks):
        name = "snapshots/snap_%06d.h5" % k
        n = write(os.path.join(run, name), fluid, t, step)
        grids.append('    <Grid Name="particles" GridType="Uniform">\n      <Time Value="%g"/>\n'
                     '      <Topology TopologyType="Polyvertex" NumberOfElements="%d"/>\n'
                     '      <Geometry GeometryType="XYZ"><DataItem Dimensions="%d 3" NumberType="Float" '
                     'Precision="8" Format="HDF">%s:/particles/position</DataItem></Geometry>\n    </Grid>\n'
                     % (t, n, n, name))
    with open(os.path.join(run, "snapshots.xmf"), "w") as f:
        f.write('<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n  <Domain>\n'
                '    <Grid Name="snapshots" GridType="Collection" CollectionType="Temporal">\n'
                + "".join(grids) + "    </Grid>\n  </Domain>\n</Xdmf>\n")
    # A hazard grid: 2 m everywhere on a 20 x 15 grid of 1 m cells.
    with open(os.path.join(run, "max_depth.asc"), "w") as f:
        f.write("ncols 20\nnrows 15\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n")
        for _ in range(15):
            f.write(" ".join(["2.0"] * 20) + "\n")


main()
