#!/usr/bin/env bash
# The main job (until the closed-loop walk lands): install, build, print the Solo-12 model summary, plan
# the forward scenario offline with the hard-constraint NLP (runs/offline-forward-footsteps/), and run
# every benchmark (the `bench` target: build/bench/*.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
"$build_dir"/bin/solo12_model_summary
"$build_dir"/bin/solo12_offline_trajectory --scenario forward --variant footsteps --out runs/offline-forward-footsteps
cmake --build "$build_dir" --target bench
echo "benchmark results: $build_dir/bench/"
