#!/bin/bash
# The CMake package for real: `cmake --install` of the build into a fresh prefix, a project outside the
# repository configured against it (find_package(solo12)), built, and run on the installed data only.
# usage: tests/package/run.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/solo12-package.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in lib/cmake/solo12/solo12Config.cmake lib/cmake/solo12/solo12Targets.cmake bin/solo12_walk \
         include/robot/robot.hpp include/robot/cli.hpp include/robot/udp_robot.hpp include/ocp/ipopt_mpc.hpp share/solo12/robot/models/solo12.urdf \
         share/solo12/experiments/configs/walk.yaml; do
  test -e "$work/prefix/$f" || { echo "not installed: $f"; exit 1; }
done
cmake -S "$here" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
# the installed data, not the source tree's (no SOLO12_DATA_DIR: the example names the package's data, and
# an installed tool finds share/solo12 beside its bin/, whatever the prefix)
unset SOLO12_DATA_DIR
out=$("$work/consumer/main" "$work/run")
echo "$out"
grep -q "model $work/prefix/share/solo12/robot/models/solo12.urdf" <<< "$out"
grep -q "files in $work/run: 1" <<< "$out"
"$work/prefix/bin/solo12_walk" --help | grep -q "$work/prefix/share/solo12/experiments/configs/walk.yaml"
"$work/prefix/bin/solo12_model_summary" | grep -q "from $work/prefix/share/solo12/robot/models/solo12.urdf"
# moved elsewhere after the install, the prefix still finds its own data
mv "$work/prefix" "$work/moved"
"$work/moved/bin/solo12_walk" --help | grep -q "$work/moved/share/solo12/experiments/configs/walk.yaml"
echo "package: installed, found, linked and run; its tools find their installed data"
