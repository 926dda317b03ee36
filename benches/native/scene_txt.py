#!/usr/bin/env python3
"""Writes a planfig scene (TOML) as the plain lines ompl_native.cpp reads.

dim D / lo x.. / hi x.. / start x.. / goal x.. / step s / clearance c /
sphere r cx.. / box min.. max..   (circles are 2D spheres)
"""
import sys
import tomllib

def fail(msg):
    sys.exit(f"{sys.argv[1]}: {msg}")


try:
    with open(sys.argv[1], "rb") as f:
        s = tomllib.load(f)
except (OSError, tomllib.TOMLDecodeError) as e:
    fail(e)
if "robot" in s:
    fail("a robot-arm scene: the native comparison plans for a point robot only")
if "map" in s or "grid" in s:
    fail("an occupancy-grid scene: the native comparison has spheres and boxes only")
d = s.get("dim")
if d not in (2, 3):
    fail(f"dim must be 2 or 3, not {d!r}")
p = s.get("planner", {})
if "step" not in p:
    fail("[planner] step is missing: the native planner's range is the scene's step")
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
