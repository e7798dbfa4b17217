#!/usr/bin/env bash
# The main job: set up, build, then run the simulated PC-maintenance session (sim/scenarios/pc_maintenance.json)
# through hal/sim and the frame loop into out/session/, and `arreg detect` on a rendered sample into out/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
ARREG_PRESETS=host
# Only the main job's packages and programs, tests and benchmarks off (the test command builds everything).
ARREG_JOB=main
ARREG_TARGETS="arreg arreg-session arreg-render"
ARREG_CMAKE_ARGS="-DARREG_BUILD_TESTS=OFF -DARREG_BUILD_BENCH=OFF"
install_packages
build_presets
cd "$ARREG_ROOT"
"$ARREG_ROOT/build/host/bin/arreg-session" --scenario "$ARREG_ROOT/sim/scenarios/pc_maintenance.json" \
  --out "$ARREG_ROOT/out/session"
bash toolchain/run_detect_sample.sh "$ARREG_ROOT/build/host/bin" "$ARREG_ROOT/out"
