#!/usr/bin/env bash
# Native OMPL reference for the anytime targets of the planner-suite issue: OMPL's own
# InformedRRTstar (C++, exact collision checks, range = the scene's step) under a wall-clock
# budget, median solution length over seeded runs. A developer's measurement, not part of CI.
#
#   benches/native/run.sh [SECONDS] [RUNS] [PLANNER] [SCENE...]
#     defaults: 0.1 s, 41 runs, informed (or: star), scenes/paper-2d.toml scenes/paper-3d-env1.toml
#
# Needs g++ and OMPL's headers and library (Debian: apt-get install libompl-dev). Arm scenes:
# cargo bench --bench native_arms (ompl_arm.cpp, side by side with planfig).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
seconds="${1:-0.1}"
runs="${2:-41}"
planner="${3:-informed}"
shift $(( $# < 3 ? $# : 3 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=("$here/../../scenes/paper-2d.toml" "$here/../../scenes/paper-3d-env1.toml")
bin="$("$here/build.sh" ompl_native)"
for s in "${scenes[@]}"; do
  txt="$(python3 "$here/scene_txt.py" "$s")" || exit 2
  printf '%s: ' "$(basename "$s" .toml)"
  printf '%s\n' "$txt" | "$bin" "$planner" "$seconds" "$runs" | tail -1
done
