#!/usr/bin/env bash
# Builds benches/native/NAME.cpp against native OMPL (once, again when the source is newer)
# and prints the binary's path: ${TMPDIR:-/tmp}/planfig-NAME.
#
#   benches/native/build.sh ompl_native|ompl_arm
#
# Needs g++ and OMPL's headers and library (Debian: apt-get install libompl-dev).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
name="${1:?usage: build.sh ompl_native|ompl_arm}"
src="$here/$name.cpp"
[ -f "$src" ] || { echo "build.sh: no $src" >&2; exit 2; }
inc="$(ls -d /usr/include/ompl-* 2>/dev/null | sort -V | tail -1)"
if [ -z "$inc" ]; then
  echo "build.sh: OMPL's headers are missing (apt-get install libompl-dev)" >&2
  exit 2
fi
bin="${TMPDIR:-/tmp}/planfig-${name//_/-}"
if [ ! -x "$bin" ] || [ "$src" -nt "$bin" ]; then
  g++ -O2 -DNDEBUG -std=c++17 -I"$inc" -I/usr/include/eigen3 "$src" -o "$bin" -lompl
fi
printf '%s\n' "$bin"
