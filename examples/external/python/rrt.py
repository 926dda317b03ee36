#!/usr/bin/env python3
"""Plain RRT (LaValle 1998) as a planfig external planner, standard library only.

Grows one tree from the start with uniform samples (goal-biased by 5 %), extends the
nearest node by at most the scene's `step`, and connects to the goal as soon as the goal
is within a step and the segment to it is free. Seeded by the problem's seed, so the same
problem gives the same answer. Point-robot scenes only (2D, 3D, grid maps); for an arm
scene it answers "no path".
"""

import math
import random
import sys
import time

from planfig_client import World, serve

GOAL_BIAS = 0.05


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def solve(problem):
    scene = problem["scene"]
    if scene.get("robot") is not None:
        print("rrt.py: arm scenes are not supported", file=sys.stderr)
        return {"success": False, "path": None}
    limits = problem["limits"]
    world = World(scene, problem.get("grid"))
    rng = random.Random(problem["seed"])
    start, goal = scene["start"], scene["goal"]
    step = scene["planner"]["step"]
    max_time = limits["max_time_s"]
    t0 = time.perf_counter()
    nodes, parents = [start], [0]
    checks = 0
    iterations = 0
    found = None
    if world.segment_free(start, goal) and dist(start, goal) <= step:
        nodes.append(goal)
        parents.append(0)
        found = 1
    while found is None and iterations < limits["max_iterations"]:
        iterations += 1
        if max_time is not None and iterations % 64 == 0 and time.perf_counter() - t0 > 0.9 * max_time:
            break
        if rng.random() < GOAL_BIAS:
            q = goal
        else:
            q = [l + rng.random() * (h - l) for l, h in zip(world.lo, world.hi)]
        near = min(range(len(nodes)), key=lambda i: dist(nodes[i], q))
        d = dist(nodes[near], q)
        if d == 0.0:
            continue
        t = min(1.0, step / d)
        new = [a + t * (b - a) for a, b in zip(nodes[near], q)]
        checks += 1
        if not world.segment_free(nodes[near], new):
            continue
        nodes.append(new)
        parents.append(near)
        if dist(new, goal) <= step:
            checks += 1
            if world.segment_free(new, goal):
                nodes.append(goal)
                parents.append(len(nodes) - 2)
                found = len(nodes) - 1
    result = {
        "success": found is not None,
        "path": None,
        "iterations": iterations,
        "collision_checks": checks,
        "plan_time_s": time.perf_counter() - t0,
        "tree": {"nodes": nodes, "parents": parents},
    }
    if found is not None:
        path, i = [], found
        while True:
            path.append(nodes[i])
            if i == 0:
                break
            i = parents[i]
        result["path"] = path[::-1]
    return result


if __name__ == "__main__":
    serve(solve)
