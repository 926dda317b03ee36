"""A small helper for planfig's external planner protocol, version 1 (standard library only).

planfig starts the planner, writes one problem per line (JSON) on its standard input and
reads one result per line on its standard output, one problem at a time; it closes standard
input when done. See the "External planners" section of planfig's README for the protocol.

Use it as:

    from planfig_client import serve

    def solve(problem):
        ...  # problem["scene"], problem["seed"], problem["limits"], ...
        return {"success": True, "path": [[x, y], ...]}

    serve(solve)

`serve` fills in "type": "result" and, when the planner leaves it out, "plan_time_s";
an exception in `solve` is reported on standard error and answered as a failure, so one
bad problem does not end the process.
"""

import json
import math
import sys
import time
import traceback

PROTOCOL = 1


def serve(solve, stdin=None, stdout=None):
    """Answers every problem read from `stdin` with `solve(problem)`, until end of input."""
    stdin = stdin or sys.stdin
    stdout = stdout or sys.stdout
    for line in stdin:
        if not line.strip():
            continue
        problem = json.loads(line)
        if problem.get("type") != "problem" or problem.get("protocol") != PROTOCOL:
            print("planfig_client: not a protocol-1 problem, ignoring it", file=sys.stderr)
            continue
        t0 = time.perf_counter()
        try:
            result = dict(solve(problem))
        except Exception:  # one failed problem is a failed run, not a dead planner
            traceback.print_exc(file=sys.stderr)
            result = {"success": False, "path": None}
        result["type"] = "result"
        result.setdefault("plan_time_s", time.perf_counter() - t0)
        # allow_nan=False: planfig would refuse a NaN anyway; fail loudly here instead.
        stdout.write(json.dumps(result, allow_nan=False, separators=(",", ":")) + "\n")
        stdout.flush()


# ---------------------------------------------------------------------------------------
# Geometry: conservative collision checks of straight segments (what planfig accepts is
# checked exactly by planfig; these tests never call a colliding segment free).
# ---------------------------------------------------------------------------------------


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _rotation(dim, rpy):
    """Rows of R: [yaw] in 2D, Rz(yaw)·Ry(pitch)·Rx(roll) (URDF's rpy) in 3D."""
    if not rpy:
        return None
    if dim == 2:
        s, c = math.sin(rpy[0]), math.cos(rpy[0])
        return [[c, -s], [s, c]]
    r, p, y = rpy
    sr, cr = math.sin(r), math.cos(r)
    sp, cp = math.sin(p), math.cos(p)
    sy, cy = math.sin(y), math.cos(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def _to_local(rot, center, p):
    """R^T (p - center)."""
    d = _sub(p, center)
    if rot is None:
        return d
    n = len(d)
    return [sum(rot[i][j] * d[i] for i in range(n)) for j in range(n)]


def segment_hits_box(a, b, lo, hi):
    """Whether the segment a-b meets the closed box [lo, hi] (slab test)."""
    t0, t1 = 0.0, 1.0
    for i in range(len(a)):
        d = b[i] - a[i]
        if abs(d) < 1e-300:
            if a[i] < lo[i] or a[i] > hi[i]:
                return False
            continue
        u, v = (lo[i] - a[i]) / d, (hi[i] - a[i]) / d
        if u > v:
            u, v = v, u
        t0, t1 = max(t0, u), min(t1, v)
        if t0 > t1:
            return False
    return True


def segment_point_distance(a, b, c):
    ab = _sub(b, a)
    L2 = _dot(ab, ab)
    t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, _dot(_sub(c, a), ab) / L2))
    q = [x + t * d for x, d in zip(a, ab)]
    return math.sqrt(_dot(_sub(q, c), _sub(q, c)))


class World:
    """A scene's bounds, obstacles (grown by the clearance and a safety margin) and grid."""

    def __init__(self, scene, grid=None):
        self.dim = scene["dim"]
        self.lo = scene["bounds_min"]
        self.hi = scene["bounds_max"]
        diag = math.sqrt(sum((h - l) ** 2 for l, h in zip(self.lo, self.hi)))
        # Grow every obstacle a little: planfig's exact answer on a tangent segment must
        # never disagree with ours.
        self.grow = scene["planner"]["clearance"] + 1e-7 * max(diag, 1.0)
        self.obstacles = scene["obstacles"]
        self.cells = []
        if grid is not None:
            res = grid["resolution"]
            ox, oy = grid["origin"]
            g = self.grow + res  # one more cell: planfig grows grids cell by cell
            for j, row in enumerate(grid["rows"]):
                for i, ch in enumerate(row):
                    if ch == "#":
                        x, y = ox + i * res, oy + j * res
                        self.cells.append(([x - g, y - g], [x + res + g, y + res + g]))

    def in_bounds(self, p):
        return all(l <= x <= h for x, l, h in zip(p, self.lo, self.hi))

    def segment_free(self, a, b):
        if not (self.in_bounds(a) and self.in_bounds(b)):
            return False
        g = self.grow
        for o in self.obstacles:
            shape = o["shape"]
            if shape == "ball":
                if segment_point_distance(a, b, o["center"]) <= o["radius"] + g:
                    return False
            elif shape == "box":
                lo, hi = o["min"], o["max"]
                rot = _rotation(self.dim, o.get("rpy"))
                if rot is None:
                    if segment_hits_box(a, b, [x - g for x in lo], [x + g for x in hi]):
                        return False
                else:
                    c = [(x + y) / 2 for x, y in zip(lo, hi)]
                    half = [(y - x) / 2 + g for x, y in zip(lo, hi)]
                    la, lb = _to_local(rot, c, a), _to_local(rot, c, b)
                    if segment_hits_box(la, lb, [-h for h in half], half):
                        return False
            elif shape == "cylinder":
                rot = _rotation(3, o.get("rpy") or [0.0, 0.0, 0.0])
                r, h = o["radius"] + g, o["length"] / 2 + g
                la, lb = _to_local(rot, o["center"], a), _to_local(rot, o["center"], b)
                if segment_hits_box(la, lb, [-r, -r, -h], [r, r, h]):
                    return False
            else:
                return False  # an unknown shape: never claim a path through it
        lo = [min(x, y) for x, y in zip(a, b)]
        hi = [max(x, y) for x, y in zip(a, b)]
        for clo, chi in self.cells:
            if clo[0] > hi[0] or chi[0] < lo[0] or clo[1] > hi[1] or chi[1] < lo[1]:
                continue
            if segment_hits_box(a, b, clo, chi):
                return False
        return True
