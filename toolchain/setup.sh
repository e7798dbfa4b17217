#!/usr/bin/env bash
# arreg set-up on Debian 12: installs the Debian packages the job uses (as root: the main job's, or with the tests'),
# then configures and builds the presets named in $ARREG_PRESETS (default: host). Sourced by main.sh and test.sh;
# also runnable.
set -euo pipefail

ARREG_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export ARREG_ROOT

# What the main job builds and runs (main.sh: the host programs, tests and benchmarks off). amd64 unless suffixed;
# :arm64 through Debian multiarch.
ARREG_PACKAGES_MAIN=(build-essential cmake ninja-build pkg-config python3 ca-certificates
  libeigen3-dev libgpiod-dev libpng-dev zlib1g-dev libgif-dev)
# What the tests add (test.sh): GoogleTest, Google Benchmark, callgrind, the linters, the HIL VMs.
ARREG_PACKAGES_TEST=(googletest libgtest-dev libbenchmark-dev valgrind
  clang-format clang-tidy   # tests/lint; clang-tidy-14 pulls libclang-common-14-dev (clang's immintrin.h etc.)
  qemu-system-x86 qemu-system-arm busybox-static)   # HIL tests (tests/hil): TCG VMs; busybox for guests + depmod
ARREG_PACKAGES_BOARD=(g++-aarch64-linux-gnu qemu-user libgpiod-dev:arm64 libpng-dev:arm64 zlib1g-dev:arm64)
# Benchmark-only and optional: the build and the tests do not need them (CMake skips what uses them when absent).
# libapriltag-dev: tests/bench/apriltag_compare.cpp, arreg against AprilTag 3 on frames of the same scene.
ARREG_PACKAGES_BENCH=(libapriltag-dev)
# The armhf Debian package (preset board-armhf): the 32-bit Arm cross compiler and :armhf libraries.
ARREG_PACKAGES_ARMHF=(g++-arm-linux-gnueabihf libgpiod-dev:armhf libpng-dev:armhf zlib1g-dev:armhf)

log() { printf '[arreg] %s\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    log "need root to install Debian packages: run this as root (or install sudo)"; return 1; fi
}

missing_packages() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || printf '%s\n' "$p"
  done
}

# The packages of the job, one a line: ARREG_JOB=main (main.sh) the main job's only; otherwise the tests' as well,
# and the board libraries of the presets in $ARREG_PRESETS.
wanted_packages() {
  printf '%s\n' "${ARREG_PACKAGES_MAIN[@]}"
  [ "${ARREG_JOB:-test}" = main ] || printf '%s\n' "${ARREG_PACKAGES_TEST[@]}" "${ARREG_PACKAGES_BENCH[@]}"
  [[ " ${ARREG_PRESETS:-host} " != *" board-aarch64 "* ]] || printf '%s\n' "${ARREG_PACKAGES_BOARD[@]}"
  [[ " ${ARREG_PRESETS:-host} " != *" board-armhf "* ]] || printf '%s\n' "${ARREG_PACKAGES_ARMHF[@]}"
}

install_packages() {
  if [[ " ${ARREG_PRESETS:-host} " == *" board-aarch64 "* ]]; then
    dpkg --print-foreign-architectures | grep -qx arm64 || as_root dpkg --add-architecture arm64
  fi
  if [[ " ${ARREG_PRESETS:-host} " == *" board-armhf "* ]]; then
    dpkg --print-foreign-architectures | grep -qx armhf || as_root dpkg --add-architecture armhf
  fi
  local want
  mapfile -t want < <(wanted_packages)
  mapfile -t missing < <(missing_packages "${want[@]}")
  if [ "${#missing[@]}" -eq 0 ]; then log "Debian packages: all present"; return 0; fi
  log "installing Debian packages: ${missing[*]}"
  as_root apt-get update -qq
  # --no-remove: the arm64 (and armhf) libraries pull libc6:arm64, which upgrades amd64 libc6 in lockstep; never remove anything.
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-remove "${missing[@]}"
}

build_presets() {
  local preset
  cd "$ARREG_ROOT"
  for preset in ${ARREG_PRESETS:-host}; do
    log "configure + build: $preset"
    # shellcheck disable=SC2086
    cmake --preset "$preset" -DARREG_HOST_BIN_DIR="$ARREG_ROOT/build/host/bin" ${ARREG_CMAKE_ARGS:-} >/dev/null
    # ARREG_TARGETS (optional): build only these targets, e.g. the main job's programs.
    # shellcheck disable=SC2086
    cmake --build --preset "$preset" -j "$(nproc)" ${ARREG_TARGETS:+--target $ARREG_TARGETS}
  done
}

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  install_packages
  build_presets
fi
