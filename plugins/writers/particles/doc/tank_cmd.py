#!/usr/bin/python3
"""A laboratory tank as a hand-written CMD file (cmd_schema/cmd-file.md), for
the particles writer's worked example (README.md, "A laboratory tank"):

a 3.22 x 1 m flat floor at z = 0 on 0.02 m cells (161 x 50), and a box
0.16 m long (x), 0.4 m wide (y) and 0.16 m high standing on it at
x in [2.40, 2.56), y in [0.30, 0.70), as a building (building_height 0.16,
building_id 1).

    tank_cmd.py OUT.cmd.h5
"""
import sys

import h5py
import numpy as np

if len(sys.argv) != 2:
    sys.exit("usage: tank_cmd.py OUT.cmd.h5")

d = 0.02                       # cell size, m (the particle spacing d0 by default)
nx, ny = 161, 50               # 3.22 m x 1.00 m
xc = (np.arange(nx) + 0.5) * d  # cell centres
yc = (np.arange(ny) + 0.5) * d
box = ((xc >= 2.40) & (xc < 2.56))[None, :] & ((yc >= 0.30) & (yc < 0.70))[:, None]  # [row j = y][column i = x]

text = h5py.string_dtype()     # variable-length UTF-8, as the CMD file's text is
with h5py.File(sys.argv[1], "w") as f:
    f.attrs["format"] = "cmdhub CMD"
    f.attrs["schema_version"] = np.int32(1)
    f.attrs["crs_epsg"] = np.int32(0)  # a laboratory: no map projection
    f.attrs["units"] = "m"
    prov = f.create_group("metadata/provenance")
    prov.create_dataset("source", data=["tank_cmd.py"], dtype=text)
    prov.create_dataset("plugin", data=["hand-written"], dtype=text)
    prov.create_dataset("options", data=[""], dtype=text)
    extra = f.create_group("metadata/extra")
    extra.create_dataset("keys", data=["description"], dtype=text)
    extra.create_dataset("values", data=["3.22 x 1 m tank with a 0.16 x 0.4 x 0.16 m box"], dtype=text)
    f.create_group("shapes")
    grids = f.create_group("grids")
    for name, values, units in [("elevation", np.zeros((ny, nx)), "m"),
                                ("building_height", np.where(box, 0.16, 0.0), "m"),
                                ("building_id", np.where(box, 1.0, 0.0), "1")]:
        g = grids.create_group(name)
        g.attrs["x0"] = 0.0    # south-west corner of the grid
        g.attrs["y0"] = 0.0
        g.attrs["dx"] = d
        g.attrs["dy"] = d
        g.attrs["nodata"] = -9999.0
        g.attrs["units"] = units
        g.create_dataset("values", data=values.astype(np.float32))  # row j = 0 is the southern row
print("tank_cmd.py: %d x %d cells of %.2f m, box of %d cells -> %s" % (nx, ny, d, int(box.sum()), sys.argv[1]))
