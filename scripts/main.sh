#!/usr/bin/env bash
# The main job: install, build, then walk the Solo-12 in Bullet through the forward scenario (to 0.8 m/s)
# with the footstep MPC solved by Ipopt (hard constraints) and by our DDP (penalty form). Each run writes
# runs/walk-forward-footsteps-<solver>/: config.yaml, timeseries.csv, mpc.csv, summary.json,
# velocities.svg, top_view.svg. Extra arguments go to solo12_walk (e.g. --scenario s-curve).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
for solver in ipopt ddp; do
  "$build_dir"/bin/solo12_walk --variant footsteps --solver "$solver" "$@"
done
