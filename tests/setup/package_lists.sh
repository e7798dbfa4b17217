#!/usr/bin/env bash
# The set-up is sized to the job (toolchain/setup.sh): the main job's install list holds none of the packages only
# the tests use, the test job's holds all of them and everything the main job needs, and main.sh asks for the main
# job with tests and benchmarks off. With --self-test, a main list that names a test package must be rejected.
# usage: package_lists.sh REPO [--self-test]
set -euo pipefail
repo=$1
test_only=(valgrind qemu-system-x86 qemu-system-arm qemu-user busybox-static clang-format clang-tidy googletest
  libgtest-dev libbenchmark-dev libapriltag-dev)

# check MAIN_LIST_FILE TEST_LIST_FILE: 0 when the lists keep the contract, 1 with the reason on stderr
check() {
  local p ok=0
  for p in "${test_only[@]}"; do
    if grep -qx "$p" "$1"; then echo "the main job installs $p, which only the tests use" >&2; ok=1; fi
    grep -qx "$p" "$2" || { echo "the test job does not install $p" >&2; ok=1; }
  done
  while read -r p; do grep -qx "$p" "$2" || { echo "the test job misses the main job's $p" >&2; ok=1; }; done < "$1"
  return $ok
}

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(ARREG_JOB=main ARREG_PRESETS=host; source "$repo/toolchain/setup.sh"; wanted_packages) > "$work/main.txt"
(ARREG_PRESETS="host host-asan board-aarch64 board-armhf"; source "$repo/toolchain/setup.sh"; wanted_packages) \
  > "$work/test.txt"
[ -s "$work/main.txt" ] || { echo "empty main list" >&2; exit 1; }
if [ "${2:-}" = --self-test ]; then
  echo valgrind >> "$work/main.txt"
  if check "$work/main.txt" "$work/test.txt" 2>/dev/null; then echo "a main list with valgrind passed" >&2; exit 1; fi
  echo "package_lists: the check rejects a main list that names a test package"
  exit 0
fi
check "$work/main.txt" "$work/test.txt"
grep -qx 'ARREG_JOB=main' "$repo/toolchain/main.sh" || { echo "main.sh does not ask for the main job" >&2; exit 1; }
grep -q -- '-DARREG_BUILD_TESTS=OFF' "$repo/toolchain/main.sh" || { echo "main.sh builds the tests" >&2; exit 1; }
echo "package_lists: main job $(wc -l < "$work/main.txt") packages, test job $(wc -l < "$work/test.txt")"
