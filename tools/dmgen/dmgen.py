#!/usr/bin/env python3
"""dmgen: synthetic DM sheets (数値地形図データ) with known ground truth.

Writes one DM sheet that follows /work/shared/DM-FORMAT.md (84-byte
Shift_JIS records, CR LF, M/H/E records, counts, mm/cm/m units) from an
analytic terrain, and a JSON ground-truth file: the terrain parameters, every
contour element's true z, every building ring.

  dmgen.py --sheet 09LD013 --output 09LD013.dm --truth 09LD013.json
  dmgen.py --sheet 09LD013 --no-contour-z ...          # contours without z, as in the paper's tiles
  dmgen.py --sheet 09LD013 --town 44000 9000 48000 10500 ...  # same town over two adjacent sheets
  dmgen.py --preset full --output big.dm               # full-size 1/2500 sheet, ~80,000 records

Axes: DM stores X = north, Y = east (plane rectangular system); the truth
file uses CMD axes, x = east, y = north, metres, like the dmd reader.

Only the Python standard library is used (cp932 codec for Shift_JIS).
"""
import argparse
import json
import math
import random
import sys

VERSION = "1.0"
REC = 84
HEADER_RECORDS = 6  # M (a), (b), (c) and one (d)(e)(f) group

# Classification codes, DM-FORMAT 2.
CODE_INDEX, CODE_MAIN = 7101, 7102
CODE_TRIANGULATION, CODE_SPOT = 7301, 7312
CODE_ROAD_EDGE = 2101
CODE_COASTLINE = 5106
CODE_BUILDING_NAME = 8131
BUILDING_CODES = {"ordinary": 3001, "solid": 3002, "shed_ordinary": 3003, "shed_solid": 3004}
UNITS = {"mm": (1, 0.001), "cm": (10, 0.01), "m": (999, 1.0)}


class GenError(Exception):
    pass


# --------------------------------------------------------------------------
# Sheet naming (DM-FORMAT 1.1, 図郭割り): zone(2) + block(2 letters, row from
# the north, column from the west, 30 x 40 km) + 1/5000 sheet (row, column
# digits, 3 x 4 km) + 1/2500 quarter (1 NW, 2 NE, 3 SW, 4 SE, 1.5 x 2 km).
def sheet_extent(sheet_id):
    """(south, west, north, east) in metres of a 1/2500 sheet id like 02JF613."""
    s = sheet_id.strip()
    if len(s) != 7 or not s[:2].isdigit() or not s[2:4].isalpha() or not s[4:7].isdigit():
        raise GenError("sheet id %r is not zone(2) block(2 letters) sheet(3 digits), e.g. 02JF613; "
                       "give --origin and --size" % sheet_id)
    row, col = ord(s[2].upper()) - ord("A"), ord(s[3].upper()) - ord("A")
    if col > 7:
        raise GenError("sheet id %r: block column %s beyond H" % (sheet_id, s[3]))
    r5, c5, q = int(s[4]), int(s[5]), int(s[6])
    if q < 1 or q > 4:
        raise GenError("sheet id %r: quarter must be 1-4" % sheet_id)
    north = 300000 - 30000 * row - 3000 * r5
    west = -160000 + 40000 * col + 4000 * c5
    if q in (3, 4):
        north -= 1500
    if q in (2, 4):
        west += 2000
    return north - 1500, west, north, west + 2000


# --------------------------------------------------------------------------
class Terrain:
    """z(x, y) = z0 + sx (x - x_ref) + sy (y - y_ref) + sum_k A_k exp(-r_k^2 / (2 s_k^2))."""

    def __init__(self, z0, sx, sy, hills, x_ref, y_ref):
        self.z0, self.sx, self.sy, self.hills = z0, sx, sy, hills
        self.x_ref, self.y_ref = x_ref, y_ref

    def z(self, x, y):
        u, v = x - self.x_ref, y - self.y_ref
        z = self.z0 + self.sx * u + self.sy * v
        for (hx, hy, a, s) in self.hills:
            d2 = (u - hx) ** 2 + (v - hy) ** 2
            if d2 < 50 * s * s:
                z += a * math.exp(-d2 / (2 * s * s))
        return z

    def describe(self):
        return {"formula": "z = z0 + slope_east*(x-x_ref) + slope_north*(y-y_ref) + "
                           "sum A*exp(-((x-x_ref-hx)^2+(y-y_ref-hy)^2)/(2 s^2))",
                "z0": self.z0, "slope_east": self.sx, "slope_north": self.sy,
                "x_ref": self.x_ref, "y_ref": self.y_ref,
                "hills": [{"hx": h[0], "hy": h[1], "A": h[2], "s": h[3]} for h in self.hills]}


# --------------------------------------------------------------------------
# Marching squares on the node lattice x0 + i g, y0 + j g: contour polylines
# at `level`, linked through the grid edges they cross.
def trace_levels(z, nx, ny, x0, y0, g, levels):
    """z[j][i] node values; returns {level: [polyline [(x, y), ...], ...]}."""
    segs = {lv: [] for lv in levels}
    sorted_levels = sorted(levels)
    import bisect
    for j in range(ny):
        zr0, zr1 = z[j], z[j + 1]
        for i in range(nx):
            a, b, c, d = zr0[i], zr0[i + 1], zr1[i + 1], zr1[i]  # SW, SE, NE, NW
            lo, hi = min(a, b, c, d), max(a, b, c, d)
            k = bisect.bisect_left(sorted_levels, lo)
            while k < len(sorted_levels) and sorted_levels[k] < hi:
                lv = sorted_levels[k]
                k += 1
                code = (a > lv) | ((b > lv) << 1) | ((c > lv) << 2) | ((d > lv) << 3)
                if code == 0 or code == 15:
                    continue
                # Edge keys: ('h', i, j) from node (i,j) to (i+1,j); ('v', i, j) from (i,j) to (i,j+1).
                S, E, N, W = ("h", i, j), ("v", i + 1, j), ("h", i, j + 1), ("v", i, j)
                table = {1: [(S, W)], 2: [(S, E)], 3: [(E, W)], 4: [(E, N)], 6: [(S, N)], 7: [(N, W)],
                         8: [(N, W)], 9: [(S, N)], 11: [(E, N)], 12: [(E, W)], 13: [(S, E)], 14: [(S, W)]}
                if code in (5, 10):
                    centre_above = (a + b + c + d) / 4 > lv
                    if code == 5:
                        pairs = [(S, E), (N, W)] if not centre_above else [(S, W), (E, N)]
                    else:
                        pairs = [(S, W), (E, N)] if not centre_above else [(S, E), (N, W)]
                else:
                    pairs = table[code]
                segs[lv].extend(pairs)
    out = {}
    for lv, pairs in segs.items():
        out[lv] = link(pairs, lambda key, lv=lv: edge_point(key, z, x0, y0, g, lv))
    return out


def edge_point(key, z, x0, y0, g, lv):
    kind, i, j = key
    if kind == "h":
        za, zb = z[j][i], z[j][i + 1]
        t = (lv - za) / (zb - za)
        return (x0 + (i + t) * g, y0 + j * g)
    za, zb = z[j][i], z[j + 1][i]
    t = (lv - za) / (zb - za)
    return (x0 + i * g, y0 + (j + t) * g)


def link(pairs, point):
    adj = {}
    for n, (p, q) in enumerate(pairs):
        adj.setdefault(p, []).append(n)
        adj.setdefault(q, []).append(n)
    used = [False] * len(pairs)
    lines = []

    def walk(start):
        keys = [start]
        cur = start
        while True:
            nxt = None
            for n in adj[cur]:
                if not used[n]:
                    nxt = n
                    break
            if nxt is None:
                break
            used[nxt] = True
            p, q = pairs[nxt]
            cur = q if p == cur else p
            keys.append(cur)
        return keys

    # Open lines first (they end on the lattice border), then loops.
    for key, ns in adj.items():
        if len(ns) == 1 and not used[ns[0]]:
            lines.append(walk(key))
    for n in range(len(pairs)):
        if not used[n]:
            lines.append(walk(pairs[n][0]))
    return [[point(k) for k in keys] for keys in lines if len(keys) >= 2]


# --------------------------------------------------------------------------
# Convex polygon clipping to a rectangle (Sutherland-Hodgman).
def clip_polygon(ring, x0, y0, x1, y1):
    def clip(pts, inside, cut):
        out = []
        for k in range(len(pts)):
            p, q = pts[k - 1], pts[k]
            ip, iq = inside(p), inside(q)
            if iq:
                if not ip:
                    out.append(cut(p, q))
                out.append(q)
            elif ip:
                out.append(cut(p, q))
        return out

    def cx(c):
        return lambda p, q: (c, p[1] + (q[1] - p[1]) * (c - p[0]) / (q[0] - p[0]))

    def cy(c):
        return lambda p, q: (p[0] + (q[0] - p[0]) * (c - p[1]) / (q[1] - p[1]), c)

    pts = list(ring)
    for inside, cut in ((lambda p: p[0] >= x0, cx(x0)), (lambda p: p[0] <= x1, cx(x1)),
                        (lambda p: p[1] >= y0, cy(y0)), (lambda p: p[1] <= y1, cy(y1))):
        if not pts:
            break
        pts = clip(pts, inside, cut)
    return pts


def area(ring):
    s = 0.0
    for k in range(len(ring)):
        x0, y0 = ring[k - 1]
        x1, y1 = ring[k]
        s += x0 * y1 - x1 * y0
    return s / 2


def open_chains(clipped, x0, y0, x1, y1):
    """The parts of a clipped outline that are not on the sheet edge: what DM
    stores as open E2 lines (DM-FORMAT 1.5)."""
    n = len(clipped)
    eps = 1e-9

    def side(p):
        s = set()
        if abs(p[0] - x0) < eps: s.add("W")
        if abs(p[0] - x1) < eps: s.add("E")
        if abs(p[1] - y0) < eps: s.add("S")
        if abs(p[1] - y1) < eps: s.add("N")
        return s

    on_edge = [bool(side(clipped[k]) & side(clipped[(k + 1) % n])) for k in range(n)]
    if not any(on_edge):
        return None
    chains = []
    for s in range(n):
        if on_edge[s - 1] and not on_edge[s]:
            chain = [clipped[s]]
            k = s
            while not on_edge[k]:
                k = (k + 1) % n
                chain.append(clipped[k])
            chains.append(chain)
    return chains


# --------------------------------------------------------------------------
def rect_ring(cx, cy, w, d, angle):
    c, s = math.cos(angle), math.sin(angle)
    pts = []
    for (u, v) in ((-w / 2, -d / 2), (w / 2, -d / 2), (w / 2, d / 2), (-w / 2, d / 2)):
        pts.append((cx + u * c - v * s, cy + u * s + v * c))
    return pts


def l_ring(cx, cy, w, d, angle):
    # An L: a w x d rectangle with its north-east quarter cut away.
    c, s = math.cos(angle), math.sin(angle)
    loc = [(-w / 2, -d / 2), (w / 2, -d / 2), (w / 2, 0), (0, 0), (0, d / 2), (-w / 2, d / 2)]
    return [(cx + u * c - v * s, cy + u * s + v * c) for (u, v) in loc]


def bbox_overlap(a, b, margin):
    return not (a[2] + margin < b[0] or b[2] + margin < a[0] or a[3] + margin < b[1] or b[3] + margin < a[1])


def ring_bbox(r):
    xs, ys = [p[0] for p in r], [p[1] for p in r]
    return (min(xs), min(ys), max(xs), max(ys))


def make_buildings(args, terrain, town, lattice_x, lattice_y):
    """Every building of the town, in world coordinates, independent of which
    sheet is being written: the same town box and seed give the same town on
    every sheet, so buildings crossing a shared edge match."""
    types, weights = [], []
    for part in args.building_types.split(","):
        name, _, w = part.partition(":")
        name = name.strip()
        if name not in BUILDING_CODES:
            raise GenError("unknown building type %r (known: %s)" % (name, ", ".join(BUILDING_CODES)))
        types.append(name)
        weights.append(float(w) if w else 1.0)
    type_floors = {}
    for part in filter(None, (args.type_floors or "").split(",")):
        name, _, n = part.partition(":")
        name = name.strip()
        if name not in BUILDING_CODES or not n.strip().isdigit() or int(n) < 1:
            raise GenError("--type-floors: %r is not TYPE:FLOORS with a type of %s and FLOORS >= 1"
                           % (part, ", ".join(BUILDING_CODES)))
        type_floors[name] = int(n)
    tx0, ty0, tx1, ty1 = town
    placed = []

    def dry(ring):
        return all(terrain.z(x, y) > args.sea_level + 0.5 for (x, y) in ring)

    cell = 50.0
    buckets = {}  # spatial hash of placed bounding boxes, cell x cell m

    def cells(bb):
        for cx in range(int(math.floor(bb[0] / cell)), int(math.floor(bb[2] / cell)) + 1):
            for cy in range(int(math.floor(bb[1] / cell)), int(math.floor(bb[3] / cell)) + 1):
                yield (cx, cy)

    def add(ring, rng, shape):
        bb = ring_bbox(ring)
        grown = (bb[0] - 2, bb[1] - 2, bb[2] + 2, bb[3] + 2)
        for c in cells(grown):
            for other in buckets.get(c, ()):
                if bbox_overlap(bb, other["bbox"], 2.0):
                    return False
        if not dry(ring):
            return False
        floors = rng.randint(args.floors[0], args.floors[1])
        t = rng.choices(types, weights)[0]
        if t in type_floors:  # after both draws, so that the town is the same with or without it
            floors = type_floors[t]
        placed.append({"ring": ring, "bbox": bb, "type": t, "code": BUILDING_CODES[t], "floors": floors,
                       "height": args.floor_height * floors, "shape": shape})
        for c in cells(bb):
            buckets.setdefault(c, []).append(placed[-1])
        return True

    # Buildings straddling each lattice line (sheet edges) inside the town,
    # seeded by the line, so that both sheets of an edge place them alike.
    for (orient, c) in [("x", v) for v in lattice_x] + [("y", v) for v in lattice_y]:
        rng = random.Random("%d-%s-%.3f" % (args.seed, orient, c))
        lo, hi = (ty0, ty1) if orient == "x" else (tx0, tx1)
        for _ in range(args.edge_buildings):
            for _try in range(20):
                t = rng.uniform(lo + 30, hi - 30)
                w, d = rng.uniform(8, 20), rng.uniform(6, 14)
                ang = rng.uniform(0, math.pi)
                off = rng.uniform(-0.3, 0.3) * min(w, d)
                cx, cy = (c + off, t) if orient == "x" else (t, c + off)
                if add(rect_ring(cx, cy, w, d, ang), rng, "rectangle"):
                    break
    rng = random.Random(args.seed)
    tries = 0
    interior = 0
    while interior < args.buildings and tries < args.buildings * 30:
        tries += 1
        w, d = rng.uniform(8, 24), rng.uniform(6, 16)
        cx, cy = rng.uniform(tx0 + 15, tx1 - 15), rng.uniform(ty0 + 15, ty1 - 15)
        ang = rng.uniform(0, math.pi / 2)
        shape = "L" if rng.random() < 0.25 else "rectangle"
        ring = l_ring(cx, cy, w, d, ang) if shape == "L" else rect_ring(cx, cy, w, d, ang)
        bb = ring_bbox(ring)
        # Interior buildings keep off the lattice lines: only the straddling
        # ones (convex) are cut by a sheet edge.
        if any(bb[0] - 1 < v < bb[2] + 1 for v in lattice_x) or any(bb[1] - 1 < v < bb[3] + 1 for v in lattice_y):
            continue
        if add(ring, rng, shape):
            interior += 1
    for k, b in enumerate(placed):
        b["id"] = k + 1
        if area(b["ring"]) < 0:
            b["ring"].reverse()
    return placed


# --------------------------------------------------------------------------
class Writer:
    """Accumulates 84-byte records; numbers are right-aligned ASCII."""

    def __init__(self):
        self.records = []

    def add(self, rec):
        if isinstance(rec, str):
            rec = rec.encode("cp932")
        if len(rec) > REC:
            raise GenError("internal: record longer than 84 bytes: %r" % rec)
        self.records.append(rec + b" " * (REC - len(rec)))
        return len(self.records)  # 1-based record number


def i_(v, w):
    s = "%d" % v
    if len(s) > w:
        raise GenError("value %d does not fit in %d digits (sheet too large for the unit?)" % (v, w))
    return s.rjust(w)


def sjis_field(text, width):
    b = text.encode("cp932")
    if len(b) > width:
        raise GenError("text %r longer than %d bytes in Shift_JIS" % (text, width))
    return b + b" " * (width - len(b))


def element_record(etype, code, eid, figure, data_kind, n, nrec, ax=None, ay=None, attr=None,
                   anno_kind=0, brk=0, level=2):
    s = "E%d%s%s%s%s%s%s%d%s%s%s%d%s%s" % (
        etype, i_(code, 4), i_(0, 2), i_(0, 4), i_(eid, 4), i_(level, 2), i_(figure, 2), data_kind,
        i_(35, 2), str(anno_kind) if anno_kind else "0", i_(0, 2), brk, i_(n, 4), i_(nrec, 4))
    s += i_(ax, 7) if ax is not None else i_(0, 7)
    s += i_(ay, 7) if ay is not None else i_(0, 7)
    s += i_(attr, 7) if attr is not None else " " * 7
    s += " 0" + " " * 7 + "2612" + "0000" + "0000" + " " * 6 + "1"
    assert len(s) == REC, len(s)
    return s


def coord_records(pts):
    recs = []
    for k in range(0, len(pts), 6):
        chunk = pts[k:k + 6]
        s = "".join(i_(x, 7) + i_(y, 7) for (x, y) in chunk)
        s += "      0      0" * (6 - len(chunk))
        recs.append(s)
    return recs


def header_record(code, counts):
    # H layer header, DM-FORMAT 1.4: total, groups, 面, 線, 円, 円弧, 点, 方向, 注記, 属性.
    total = sum(counts.values())
    s = "H " + i_(code, 4) + i_(0, 2) + i_(0, 4) + i_(0, 4) + i_(1, 2) + i_(total, 5) + i_(0, 5)
    for t in (1, 2, 3, 4, 5, 6, 7, 8):
        s += i_(counts.get(t, 0), 5)
    s += "0" + "2612" + "0000" + "0000" + " 3"
    return s


# --------------------------------------------------------------------------
def generate(args):
    unit_code, unit = UNITS[args.unit]
    if args.origin:
        south, west = args.origin
        size_n, size_e = args.size
        north, east = south + size_n, west + size_e
    else:
        south, west, north, east = sheet_extent(args.sheet)
        if args.size:
            north, east = south + args.size[0], west + args.size[1]
    for v in (south, west, north, east):
        if abs(v - round(v)) > 1e-9:
            raise GenError("sheet corners must be whole metres (record (b) holds metres)")
    south, west, north, east = int(round(south)), int(round(west)), int(round(north)), int(round(east))
    town = tuple(args.town) if args.town else (west, south, east, north)  # x0 y0 x1 y1 (east, north)
    g = args.grid
    nx, ny = int(round((east - west) / g)), int(round((north - south) / g))
    if abs(nx * g - (east - west)) > 1e-9 or abs(ny * g - (north - south)) > 1e-9:
        raise GenError("--grid %g does not divide the sheet size" % g)

    terrain = Terrain(args.z0, args.slope_east, args.slope_north, [tuple(h) for h in args.hill],
                      town[0], town[1])
    rng = random.Random("%d-%s" % (args.seed, args.sheet))

    def rel(x, y):
        # CMD (x east, y north) -> DM (X north, Y east) relative, in the unit.
        return (int(round((y - south) / unit)), int(round((x - west) / unit)))

    layers = {}  # layer code -> list of element dicts

    def element(layer, **kw):
        layers.setdefault(layer, []).append(kw)

    truth = {"generator": "dmgen " + VERSION, "sheet": {}, "terrain": terrain.describe(),
             "dz": args.dz, "index_every": args.index_every, "sea_level": args.sea_level,
             "contour_z_written": not args.no_contour_z, "contours": [], "points": [], "buildings": [],
             "roads": 0, "coastline_elements": 0}

    # Terrain on the lattice.
    z = [[terrain.z(west + i * g, south + j * g) for i in range(nx + 1)] for j in range(ny + 1)]
    zmin = min(min(r) for r in z)
    zmax = max(max(r) for r in z)
    levels = []
    k = math.floor(max(zmin, args.sea_level) / args.dz) + 1
    while k * args.dz < zmax:
        lv = k * args.dz
        if lv > args.sea_level:
            levels.append(lv)
        k += 1
    trace = list(levels)
    coast = args.sea_level if zmin < args.sea_level < zmax else None
    if coast is not None:
        trace.append(coast)
    lines = trace_levels(z, nx, ny, west, south, g, trace)

    def split(line):
        m = max(2, args.max_points)
        out, k = [], 0
        while k < len(line) - 1:
            out.append(line[k:k + m])
            k += m - 1
        return out

    unit_z = lambda v: int(round(v / unit))
    for lv in levels:
        idx = abs(lv / (args.dz * args.index_every) - round(lv / (args.dz * args.index_every))) < 1e-9
        code = CODE_INDEX if idx else CODE_MAIN
        for line in lines[lv]:
            for piece in split(line):
                element(7100, etype=2, code=code, pts=piece, attr=None if args.no_contour_z else unit_z(lv),
                        truth={"kind": "contour", "z": lv, "code": code})
    if coast is not None:
        for line in lines[coast]:
            for piece in split(line):
                element(5100, etype=2, code=CODE_COASTLINE, pts=piece, truth={"kind": "coast"})
                truth["coastline_elements"] += 1

    # Control points and spot heights (E5 with z in 属性数値, and E7 labels).
    def dry_point():
        for _ in range(200):
            x, y = rng.uniform(west + 20, east - 20), rng.uniform(south + 20, north - 20)
            if terrain.z(x, y) > args.sea_level + 1:
                return x, y
        return None

    for code, count in ((CODE_TRIANGULATION, args.control_points), (CODE_SPOT, args.spot_heights)):
        for _ in range(count):
            p = dry_point()
            if p is None:
                break
            zt = terrain.z(*p)
            element(7300, etype=7, code=code, pts=[(p[0] + 3, p[1] + 3)], text="%.1f" % zt, anno_kind=2,
                    truth=None)
            element(7300, etype=5, code=code, pts=[p], attr=unit_z(zt), truth={"kind": "point", "z": zt})

    # Roads: pairs of road edges (6 m apart) across the sheet.
    for r in range(args.roads):
        horizontal = r % 2 == 0
        if horizontal:
            yc = south + (north - south) * (r + 1) / (args.roads + 1)
            for off in (-3.0, 3.0):
                pts = [(west + k * (east - west) / 8, yc + off + 2 * math.sin(k)) for k in range(9)]
                pts[0] = (west, pts[0][1])
                pts[-1] = (east, pts[-1][1])
                element(2100, etype=2, code=CODE_ROAD_EDGE, pts=pts, figure=15, truth=None)
        else:
            xc = west + (east - west) * (r + 1) / (args.roads + 1)
            for off in (-3.0, 3.0):
                pts = [(xc + off + 2 * math.sin(k), south + k * (north - south) / 8) for k in range(9)]
                pts[0] = (pts[0][0], south)
                pts[-1] = (pts[-1][0], north)
                element(2100, etype=2, code=CODE_ROAD_EDGE, pts=pts, figure=15, truth=None)
        truth["roads"] += 2

    # Buildings.
    size_e, size_n = east - west, north - south
    lat_x = [west + k * size_e for k in range(-100, 101) if town[0] <= west + k * size_e <= town[2]]
    lat_y = [south + k * size_n for k in range(-100, 101) if town[1] <= south + k * size_n <= town[3]]
    for b in make_buildings(args, terrain, town, lat_x, lat_y):
        bb = b["bbox"]
        if bb[2] < west or bb[0] > east or bb[3] < south or bb[1] > north:
            continue
        inside = bb[0] > west and bb[2] < east and bb[1] > south and bb[3] < north
        tb = {"id": b["id"], "type": b["type"], "code": b["code"], "floors": b["floors"], "height": b["height"],
              "shape": b["shape"], "ring": [list(p) for p in b["ring"]], "area": area(b["ring"]),
              "in_sheet": "inside" if inside else "clipped", "elements": []}
        if inside:
            ring = b["ring"] + [b["ring"][0]]
            element(3000, etype=1, code=b["code"], pts=ring, truth={"kind": "building", "id": b["id"]})
            tb["clipped_area"] = tb["area"]
        else:
            clipped = clip_polygon(b["ring"], west, south, east, north)
            if len(clipped) < 3 or abs(area(clipped)) < 1e-6:
                continue
            tb["clipped_ring"] = [list(p) for p in clipped]
            tb["clipped_area"] = abs(area(clipped))
            chains = open_chains(clipped, west, south, east, north)
            if chains is None:  # touches no edge after all
                element(3000, etype=1, code=b["code"], pts=clipped + [clipped[0]],
                        truth={"kind": "building", "id": b["id"]})
            else:
                for ch in chains:
                    element(3000, etype=2, code=b["code"], pts=ch, truth={"kind": "building", "id": b["id"]})
        truth["buildings"].append(tb)
        if args.names and b["id"] % args.names == 0:
            cx = sum(p[0] for p in b["ring"]) / len(b["ring"])
            cy = sum(p[1] for p in b["ring"]) / len(b["ring"])
            if west < cx < east and south < cy < north:
                element(8100, etype=7, code=CODE_BUILDING_NAME, pts=[(cx, cy)],
                        text="建物%s" % "".join(chr(0xFF10 + int(c)) for c in str(b["id"])), anno_kind=1,
                        truth=None)

    # ------------------------------------------------------------------
    # Records.
    w = Writer()
    w.add(b"M " + sjis_field(args.sheet, 8) + sjis_field(args.name, 20) + i_(args.level, 5).encode() +
          sjis_field(args.title, 30) + b" 0" + b"11")
    n_elements = sum(len(v) for v in layers.values())
    body = Writer()
    for layer in sorted(layers):
        els = layers[layer]
        counts = {}
        for e in els:
            counts[e["etype"]] = counts.get(e["etype"], 0) + 1
        body.add(header_record(layer, counts))
        for eid, e in enumerate(els, start=1):
            et = e["etype"]
            raw = [rel(x, y) for (x, y) in e["pts"]]
            if et in (1, 2):
                recs = coord_records(raw)
                rno = body.add(element_record(et, e["code"], eid, e.get("figure", 0), 2, len(raw), len(recs),
                                              attr=e.get("attr")))
                for r in recs:
                    body.add(r)
            elif et == 5:
                rno = body.add(element_record(5, e["code"], eid, 0, 0, 0, 0, ax=raw[0][0], ay=raw[0][1],
                                              attr=e.get("attr")))
            elif et == 7:
                tb = e["text"].encode("cp932")
                n = len(tb) // 2 if e["anno_kind"] == 1 else len(tb)
                nrec = (len(tb) + 63) // 64
                rno = body.add(element_record(7, e["code"], eid, 0, 4, n, nrec, ax=raw[0][0], ay=raw[0][1],
                                              anno_kind=e["anno_kind"]))
                for k in range(nrec):
                    chunk = tb[64 * k:64 * (k + 1)]
                    body.add(("0" + i_(0, 7) + i_(20 if e["anno_kind"] == 1 else 15, 5) + i_(0, 5) + " 4").encode()
                             + chunk)
            t = e.get("truth")
            if t:
                rec_in_file = rno + HEADER_RECORDS
                if t["kind"] == "contour":
                    entry = {"record": rec_in_file, "element_id": eid, "code": t["code"], "z": t["z"],
                             "n_points": len(raw)}
                    if args.truth_vertices:
                        entry["vertices"] = [[round(x, 6), round(y, 6)] for (x, y) in e["pts"]]
                    truth["contours"].append(entry)
                elif t["kind"] == "point":
                    x, y = e["pts"][0]
                    truth["points"].append({"record": rec_in_file, "code": e["code"], "x": x, "y": y,
                                            "z": t["z"], "z_stored": e["attr"] * unit})
                elif t["kind"] == "building":
                    for tb_ in truth["buildings"]:
                        if tb_["id"] == t["id"]:
                            tb_["elements"].append({"record": rec_in_file, "type": et})
    # (b): corners in metres, counts, unit; DM-FORMAT 1.3.
    w.add(i_(south, 7) + i_(west, 7) + i_(north, 7) + i_(east, 7) + i_(n_elements, 9) + i_(len(body.records), 7)
          + i_(unit_code, 3) + i_(north, 7) + i_(west, 7) + i_(south, 7) + i_(east, 7))
    w.add("")  # (c): neighbours left blank
    # One (d)(e)(f) group (修正回数 0): (d)[9] = 1 (f) record; (e) fractions 0.
    w.add("2612261201" + "dmgen".ljust(20) + " " * 40 + i_(args.level, 5))
    w.add(sjis_field("合成データ", 40) + b"   0   0")
    w.add("C00A000000000000000000")
    assert len(w.records) == HEADER_RECORDS
    records = w.records + body.records

    truth["sheet"] = {"id": args.sheet, "south": south, "west": west, "north": north, "east": east,
                      "unit_code": unit_code, "unit_m": unit, "level": args.level, "town": list(town),
                      "records": len(records), "elements": n_elements}
    truth["counts"] = {"contour_elements": len(truth["contours"]), "contour_levels": len(levels),
                       "points": len(truth["points"]), "buildings": len(truth["buildings"]),
                       "buildings_clipped": sum(1 for b in truth["buildings"] if b["in_sheet"] == "clipped")}
    return records, truth


def main(argv=None):
    ap = argparse.ArgumentParser(prog="dmgen", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--version", action="version", version="dmgen " + VERSION)
    ap.add_argument("--preset", choices=["full"], help="full: a full-size 1/2500 sheet of ~80,000 records")
    ap.add_argument("--sheet", default="09LD013", help="sheet id (zone + block + sheet), sets the extent")
    ap.add_argument("--origin", type=float, nargs=2, metavar=("SOUTH", "WEST"),
                    help="south-west corner (north, east in metres) instead of the sheet id's")
    ap.add_argument("--size", type=float, nargs=2, metavar=("NS", "EW"),
                    help="sheet size north-south and east-west, m (default 1500 2000)")
    ap.add_argument("--name", default="合成図郭", help="sheet name (Shift_JIS, 20 bytes)")
    ap.add_argument("--title", default="合成ＤＭデータ", help="title (Shift_JIS, 30 bytes)")
    ap.add_argument("--level", type=int, default=2500, help="map level (地図情報レベル)")
    ap.add_argument("--unit", choices=sorted(UNITS), default="mm", help="coordinate unit")
    ap.add_argument("--z0", type=float, default=-4.0, help="terrain height at the reference point, m")
    ap.add_argument("--slope-east", type=float, default=0.03, help="terrain slope along x (east)")
    ap.add_argument("--slope-north", type=float, default=0.005, help="terrain slope along y (north)")
    ap.add_argument("--hill", type=float, nargs=4, action="append", default=None,
                    metavar=("HX", "HY", "A", "S"),
                    help="Gaussian hill at (HX, HY) m from the reference point, amplitude A m, width S m; repeatable")
    ap.add_argument("--sea-level", type=float, default=0.0, help="below it: sea, no contours, no buildings")
    ap.add_argument("--dz", type=float, default=2.0, help="main contour interval, m")
    ap.add_argument("--index-every", type=int, default=5, help="every n-th contour is an index contour (7101)")
    ap.add_argument("--no-contour-z", action="store_true",
                    help="leave 属性数値 of contours blank, as in the paper's tiles")
    ap.add_argument("--grid", type=float, default=5.0, help="tracing lattice spacing, m")
    ap.add_argument("--max-points", type=int, default=40, help="contours are split into elements of at most this many points")
    ap.add_argument("--control-points", type=int, default=2, help="7301 triangulation points")
    ap.add_argument("--spot-heights", type=int, default=12, help="7312 spot heights")
    ap.add_argument("--buildings", type=int, default=40, help="buildings inside the town (not on sheet edges)")
    ap.add_argument("--edge-buildings", type=int, default=2, help="buildings straddling each sheet edge line of the town")
    ap.add_argument("--building-types", default="ordinary:6,solid:2,shed_ordinary:1,shed_solid:1",
                    help="types and weights")
    ap.add_argument("--floors", type=int, nargs=2, default=[1, 5], metavar=("MIN", "MAX"),
                    help="floors of each building, uniform in MIN..MAX (truth only: DM has no floors field)")
    ap.add_argument("--type-floors", default="", metavar="TYPE:N,...",
                    help="floors by building type, e.g. ordinary:2,solid:3,shed_ordinary:1,shed_solid:1 "
                         "(overrides --floors for the types named; truth only)")
    ap.add_argument("--floor-height", type=float, default=3.0, help="m per floor, for the truth's building height")
    ap.add_argument("--town", type=float, nargs=4, metavar=("X0", "Y0", "X1", "Y1"),
                    help="box (east, north, m) holding the town; the same box and seed on adjacent sheets give one town")
    ap.add_argument("--names", type=int, default=5, help="a full-width name annotation (8131) on every n-th building; 0 none")
    ap.add_argument("--roads", type=int, default=2, help="roads (pairs of 2101 road edges)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lf", action="store_true", help="LF line ends instead of CR LF")
    ap.add_argument("--bom", action="store_true", help="start with a UTF-8 BOM (tolerance tests)")
    ap.add_argument("--eof-mark", action="store_true", help="end with 0x1A (tolerance tests)")
    ap.add_argument("--truth", help="ground-truth JSON file")
    ap.add_argument("--truth-vertices", action="store_true", help="store every contour vertex in the truth")
    ap.add_argument("--output", "-o", required=True, help="DM file to write")
    args = ap.parse_args(argv)
    if args.hill is None:
        args.hill = [[1200.0, 800.0, 30.0, 250.0]]
    if args.preset == "full":
        # A steep, hilly full-size sheet: about 80,000 records, as a real 1/2500 sheet (02JF613 has 80,929).
        args.hill = [[300.0, 300.0, 160.0, 200.0], [900.0, 250.0, 120.0, 150.0], [1500.0, 400.0, 180.0, 220.0],
                     [1850.0, 1100.0, 140.0, 180.0], [1200.0, 900.0, 200.0, 250.0], [500.0, 1000.0, 150.0, 170.0],
                     [200.0, 1350.0, 110.0, 140.0], [1600.0, 1400.0, 130.0, 160.0], [800.0, 1350.0, -60.0, 120.0]]
        args.grid = 2.5
        args.max_points = 32
        args.slope_east = 0.06
        args.buildings = 6000
        args.edge_buildings = 10
        args.spot_heights = 2000
        args.control_points = 10
        args.roads = 8
    try:
        records, truth = generate(args)
    except GenError as e:
        print("dmgen: " + str(e), file=sys.stderr)
        return 1
    eol = b"\n" if args.lf else b"\r\n"
    data = (b"\xEF\xBB\xBF" if args.bom else b"") + eol.join(records) + eol + (b"\x1A" if args.eof_mark else b"")
    tmp = args.output + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    import os
    os.replace(tmp, args.output)
    if args.truth:
        with open(args.truth + ".tmp", "w", encoding="utf-8") as f:
            json.dump(truth, f, ensure_ascii=False, indent=1)
        os.replace(args.truth + ".tmp", args.truth)
    print("dmgen: %s: sheet %s, %d records, %d elements, %d contour elements, %d buildings (%d clipped)" % (
        args.output, args.sheet, len(records), truth["sheet"]["elements"], truth["counts"]["contour_elements"],
        truth["counts"]["buildings"], truth["counts"]["buildings_clipped"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
