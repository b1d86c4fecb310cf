#!/usr/bin/python3
"""Writes a larger PLATEAU building file from the 13-building Yokosuka sample:
copies of its city objects on a lattice, each copy shifted in latitude and
longitude (heights kept) and its gml:ids made unique. For the speed benchmark
(issue 18, item 8: a 1,000-building file) and for examples that need PLATEAU
buildings on another place (synthetic: the buildings are Yokosuka's).

  make_city.py --buildings 1000 --output city.gml [--origin LAT LON] [--step DEG]
               [--sample 52397519_bldg_6697_op.gml]

--origin puts the south-west corner of the sample's envelope at LAT LON
(default: where it is); --step is the lattice spacing in degrees (default
0.004, the sample is 0.0033 x 0.0033 deg)."""
import argparse
import math
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--buildings", type=int, default=1000)
ap.add_argument("--output", required=True)
ap.add_argument("--origin", type=float, nargs=2, metavar=("LAT", "LON"))
ap.add_argument("--step", type=float, default=0.004)
ap.add_argument("--sample", default=os.path.join(here, "..", "test", "data", "52397519_bldg_6697_op.gml"))
a = ap.parse_args()

text = open(a.sample, encoding="utf-8-sig").read()
first = text.index("<core:cityObjectMember>")
last = text.rindex("</core:cityObjectMember>") + len("</core:cityObjectMember>")
head, body, tail = text[:first], text[first:last], text[last:]
members = re.findall(r"<core:cityObjectMember>.*?</core:cityObjectMember>", body, re.S)
per_copy = sum(m.count("<bldg:Building ") for m in members)
copies = max(1, math.ceil(a.buildings / per_copy))
side = math.ceil(math.sqrt(copies))

env = re.search(r"<gml:lowerCorner>(\S+) (\S+) (\S+)</gml:lowerCorner>", head)
lat0, lon0 = float(env.group(1)), float(env.group(2))
base_lat, base_lon = (a.origin if a.origin else (lat0, lon0))
num = re.compile(r"(<gml:posList[^>]*>)([^<]*)(</gml:posList>)")


def shift(m, dlat, dlon):
    v = m.group(2).split()
    out = []
    for k in range(0, len(v) - 2, 3):
        out.append("%.12f %.12f %s" % (float(v[k]) + dlat, float(v[k + 1]) + dlon, v[k + 2]))
    return m.group(1) + " ".join(out) + m.group(3)


written = 0
with open(a.output, "w", encoding="utf-8") as f:
    f.write(head)
    for c in range(copies):
        dlat = base_lat - lat0 + (c // side) * a.step
        dlon = base_lon - lon0 + (c % side) * a.step
        for m in members:
            if written >= a.buildings and "<bldg:Building " in m:
                continue
            s = num.sub(lambda mm: shift(mm, dlat, dlon), m)
            s = re.sub(r'gml:id="([^"]+)"', lambda mm: 'gml:id="%s_c%d"' % (mm.group(1), c), s)
            s = re.sub(r'xlink:href="#([^"]+)"', lambda mm: 'xlink:href="#%s_c%d"' % (mm.group(1), c), s)
            written += s.count("<bldg:Building ")
            f.write(s)
    f.write(tail)
print("make_city: %d buildings (%d copies of %d) -> %s, %.1f MB"
      % (written, copies, per_copy, a.output, os.path.getsize(a.output) / 1e6), file=sys.stderr)
