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
# instrumented binary's instructions, not the firmware's).
log "ctest: host"
ctest --preset host -j "$(nproc)" || status=1
log "ctest: host-asan (all but golden and timing)"
ctest --preset host-asan -j "$(nproc)" -LE "golden|timing" || status=1
log "ctest: board-aarch64 (under qemu-aarch64, with the host/board identity check)"
ctest --preset board-aarch64 -j "$(nproc)" || status=1
log "package: armhf (arreg-fw .deb built with CPack, contents checked)"
{ cpack --preset board-armhf >/dev/null &&
  bash tests/package/check_deb.sh "build/board-armhf/arreg-fw_$(sed -n 's/^project(arreg VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)_armhf.deb" \
    armhf "$ARREG_ROOT/build/host/bin/arreg-fw"; } || status=1
exit $status
