#!/usr/bin/env bash
# The whole test suite: set up, build host, sanitizer and board (aarch64) builds, run every test.
# The board build's tests run under qemu-aarch64, and its arreg must print byte-identical detections to the host's.
# Both board Debian packages are built: arm64 (and checked) by the board-aarch64 tests, armhf here.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
ARREG_PRESETS="host host-asan board-aarch64 board-armhf"
install_packages
build_presets
cd "$ARREG_ROOT"
status=0
# The sanitizer build runs everything but the golden label: those are the long rendered-frame runs, already run
# by the host build; under ASan they take about ten times as long and find nothing the unit tests do not reach.
# Nor the timing label: its instruction counts come from valgrind, which does not run ASan builds (and counts an
# instrumented binary's instructions, not the firmware's). Nor the arm64 HIL VMs: they boot the board build's
# package, the same bytes the host run's arm64 VMs boot, so under host-asan they would repeat ~4 minutes of work; the
# x86 VMs run the sanitizer build's own arreg-fw and stay.
# The lint tests (clang-format, clang-tidy: tests/lint) exist in the host build only, so they run once.
log "ctest: host"
ctest --preset host -j "$(nproc)" || status=1
log "ctest: host-asan (all but golden, timing and the arm64 HIL VMs)"
ctest --preset host-asan -j "$(nproc)" -LE "golden|timing" -E '^hil[.]arm64_' || status=1
log "ctest: board-aarch64 (under qemu-aarch64, with the host/board identity check)"
ctest --preset board-aarch64 -j "$(nproc)" || status=1
log "package: armhf (arreg-fw .deb built with CPack, contents checked)"
{ cpack --preset board-armhf >/dev/null &&
  bash tests/package/check_deb.sh "build/board-armhf/arreg-fw_$(sed -n 's/^project(arreg VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)_armhf.deb" \
    armhf "$ARREG_ROOT/build/host/bin/arreg-fw"; } || status=1
# The 32-bit build computes with the software 128-bit integer: its poses must be the host's, byte for byte.
log "armhf identity: arreg poses under qemu-arm on the golden frames"
poses=build/host/tests/golden/poses
if [ -f "$poses/poses.jsonl" ] && [ -x build/board-armhf/bin/arreg ]; then
  mapfile -t frames < <(find "$poses/frames" -name '*.pgm' | sort)
  qemu-arm -L /usr/arm-linux-gnueabihf build/board-armhf/bin/arreg poses --camera tests/data/camera_default.json \
    --target tests/data/target_default.json "${frames[@]}" > build/board-armhf/poses.jsonl &&
    cmp build/board-armhf/poses.jsonl "$poses/poses.jsonl" || { log "armhf poses differ from the host's"; status=1; }
else
  log "armhf identity: golden poses or the armhf arreg missing"; status=1
fi
exit $status
