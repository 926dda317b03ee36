#!/usr/bin/env python3
"""The external planner of `cargo bench --bench external`: answers every problem at once
with the fixed result line given as its argument, without parsing the problem, so that
its own time is only reading a line and writing one."""

import sys

ANSWER = sys.argv[1] + "\n"
for _ in sys.stdin:
    sys.stdout.write(ANSWER)
    sys.stdout.flush()
