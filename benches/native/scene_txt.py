#!/usr/bin/env python3
"""Writes a planfig scene (TOML) as the plain lines ompl_native.cpp reads.

dim D / lo x.. / hi x.. / start x.. / goal x.. / step s / clearance c /
sphere r cx.. / box min.. max..   (circles are 2D spheres)
"""
import sys
import tomllib

with open(sys.argv[1], "rb") as f:
    s = tomllib.load(f)
d = s["dim"]
p = s.get("planner", {})
out = [f"dim {d}", "lo " + " ".join(map(str, s["bounds"]["min"])),
       "hi " + " ".join(map(str, s["bounds"]["max"])),
       "start " + " ".join(map(str, s["start"])), "goal " + " ".join(map(str, s["goal"])),
       f"step {p['step']}", f"clearance {p.get('clearance', 0.0)}"]
for o in s.get("obstacle", []):
    if o["shape"] in ("circle", "sphere"):
        out.append(f"sphere {o['radius']} " + " ".join(map(str, o["center"])))
    elif o["shape"] == "box":
        out.append("box " + " ".join(map(str, o["min"] + o["max"])))
    else:
        sys.exit(f"{sys.argv[1]}: obstacle shape {o['shape']!r} is not supported here")
print("\n".join(out))
