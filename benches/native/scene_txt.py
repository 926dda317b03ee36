#!/usr/bin/env python3
"""Writes a planfig scene (TOML) as the plain lines ompl_native.cpp reads.

dim D / lo x.. / hi x.. / start x.. / goal x.. / step s / clearance c /
sphere r cx.. / box min.. max.. / obox c.. half.. R.. / cylinder r half_length c.. R..
(circles are 2D spheres; R is the D x D rotation, row by row: R = Rz(yaw) Ry(pitch) Rx(roll)
in 3D, the yaw alone in 2D, as planfig computes it; a box with rpy all zero is a box)
"""
import math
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


def rotation(rpy):
    """planfig's rotation matrix of rpy (one angle in 2D, three in 3D), row by row."""
    if len(rpy) == 1:
        s_, c = math.sin(rpy[0]), math.cos(rpy[0])
        return [[c, -s_], [s_, c]]
    (sr, cr), (sp, cp), (sy, cy) = ((math.sin(a), math.cos(a)) for a in rpy)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def nums(v):
    return " ".join(map(repr, v))


for o in s.get("obstacle", []):
    rpy = o.get("rpy")
    if o["shape"] in ("circle", "sphere"):
        out.append(f"sphere {o['radius']} " + " ".join(map(str, o["center"])))
    elif o["shape"] == "box" and (rpy is None or not any(rpy)):
        out.append("box " + " ".join(map(str, o["min"] + o["max"])))
    elif o["shape"] == "box":
        lo, hi = o["min"], o["max"]
        c = [(a + b) * 0.5 for a, b in zip(lo, hi)]
        h = [(b - a) * 0.5 for a, b in zip(lo, hi)]
        r = [x for row in rotation(rpy) for x in row]
        out.append(f"obox {nums(c)} {nums(h)} {nums(r)}")
    elif o["shape"] == "cylinder":
        r = [x for row in rotation(rpy or [0.0, 0.0, 0.0]) for x in row]
        out.append(f"cylinder {o['radius']!r} {o['length'] * 0.5!r} {nums(o['center'])} {nums(r)}")
    else:
        sys.exit(f"{sys.argv[1]}: obstacle shape {o['shape']!r} is not supported here")
print("\n".join(out))
