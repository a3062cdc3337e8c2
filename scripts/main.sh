#!/usr/bin/env bash
# The main job: install, build, then print the Solo-12 model summary and run the benchmarks
# (the `bench` target: results in build/bench/*.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
"$build_dir"/bin/solo12_model_summary
cmake --build "$build_dir" --target bench
echo "benchmark results: $build_dir/bench/"
