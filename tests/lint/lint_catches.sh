#!/usr/bin/env bash
# Proves the lint configuration can fail: plants known faults in files written under WORK_DIR (never in the
# tree, so the real runs do not see them) and checks that the tool reports each one by name, while a clean
# control file with the same includes passes.
# Usage: tests/lint/lint_catches.sh tidy|format WORK_DIR
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
mode=${1:?tidy or format}
work=${2:?work directory}
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ "$mode" = format ]; then
  printf 'int  f( int x ){return x+1 ;}\n' >"$work/bad.cpp"
  printf 'int f(int x) { return x + 1; }\n' >"$work/good.cpp"
  set +e
  out=$(bash "$ROOT/toolchain/format.sh" --check "$work/bad.cpp" "$work/good.cpp" 2>&1)
  rc=$?
  set -e
  echo "$out"
  [ $rc -eq 1 ] || fail "format.sh --check exit $rc on an unformatted file, expected 1"
  grep -q '\(^\|/\)bad\.cpp$' <<<"$out" || fail "bad.cpp not listed"
  ! grep -q '\(^\|/\)good\.cpp$' <<<"$out" || fail "good.cpp listed although formatted"
  bash "$ROOT/toolchain/format.sh" "$work/bad.cpp"
  cmp -s "$work/bad.cpp" "$work/good.cpp" || fail "format.sh did not format bad.cpp to the expected text"
  bash "$ROOT/toolchain/format.sh" --check "$work/bad.cpp" || fail "--check still fails after format.sh"
  echo "PASS: the format check flags an unformatted file, and format.sh fixes it"
  exit 0
fi

[ "$mode" = tidy ] || fail "unknown mode $mode"
tidy=${ARREG_CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || true)}
[ -n "$tidy" ] || fail "clang-tidy not found"

# One fault per check family; the control does the same work the accepted way.
{
  echo '#include <unistd.h>'
  echo
  echo '#include <cstdint>'
  echo
  echo '#include "core/result.hpp"'
  echo
  echo 'namespace fixture {'
  echo 'enum class E : uint8_t { kBad };'
  echo 'arreg::Status<E> mayFail(int x) { return x < 0 ? arreg::Status<E>(E::kBad) : arreg::Status<E>::ok(); }'
} >"$work/common.inc"
{
  cat "$work/common.inc"
  echo 'void discardsStatus() { mayFail(1); }'
  echo 'void discardsRead(int fd, char* buf) { ::read(fd, buf, 1); }'
  echo 'float narrows(double d) { float f = d; return f; }'
  echo 'int longFunction(int x) {'
  for i in $(seq 1 200); do echo "  x = x * 3 + $i;"; done
  echo '  return x;'
  echo '}'
  echo '}  // namespace fixture'
} >"$work/bad.cpp"
{
  cat "$work/common.inc"
  echo 'void keepsStatus() { (void)mayFail(1); }'
  echo 'bool checksRead(int fd, char* buf) { return ::read(fd, buf, 1) == 1; }'
  echo 'float converts(double d) { return float(d); }'
  echo '}  // namespace fixture'
} >"$work/good.cpp"

run() {
  "$tidy" --config-file="$ROOT/.clang-tidy" --quiet "$1" -- -std=c++20 -Wall -Wextra \
    -I"$ROOT/firmware/core/include" 2>&1 | grep -v '^[0-9]* warnings\? \(and [0-9]* errors\? \)\?generated'
  return "${PIPESTATUS[0]}"
}
set +e
good=$(run "$work/good.cpp")
good_rc=$?
bad=$(run "$work/bad.cpp")
bad_rc=$?
set -e
echo "--- control (expected clean):"; echo "$good"
echo "--- planted faults (expected four errors):"; echo "$bad"
[ $good_rc -eq 0 ] || fail "the clean control fails (exit $good_rc): the configuration or the includes are broken"
! grep -q 'warning:\|error:' <<<"$good" || fail "the clean control has findings"
[ $bad_rc -ne 0 ] || fail "clang-tidy passed the planted faults"
for check in clang-diagnostic-unused-result bugprone-unused-return-value bugprone-narrowing-conversions \
             readability-function-size; do
  grep -q "error: .*\[$check\(,[a-z-]*\)*\]" <<<"$bad" || fail "no error from $check"
done
grep -q "function 'longFunction' exceeds" <<<"$bad" || fail "readability-function-size did not name longFunction"
echo "PASS: each planted fault is an error of its check, the control is clean"
