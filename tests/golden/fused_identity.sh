#!/usr/bin/env bash
# The board build draws byte-identical inertially predicted poses to the host build: the frame loop
# (tests/golden/fused_replay.cpp) over the first frames of a scenario and its IMU bytes, both rendered by the host
# (tests/hil/tools/hil_session_export.cpp), its output compared with cmp. The board's program runs under
# qemu-aarch64. At least one frame must draw a pose predicted by the gyro, and one a pose dead-reckoned by it.
# usage: fused_identity.sh HOST_BIN WORK_DIR SCENARIO FRAMES BOARD_FUSED_REPLAY...
set -euo pipefail
host=$1 work=$2 scenario=$3 frames=$4; shift 4
for tool in fused_replay hil_session_export; do
  [ -x "$host/$tool" ] || { echo "host build missing $host/$tool (build the host preset first)" >&2; exit 1; }
done
rm -rf "$work"
mkdir -p "$work"
"$host/hil_session_export" --scenario "$scenario" --out "$work/session" --max-frames "$frames" >/dev/null
# frame k of the scenario is captured at k / 60 s (the scenarios' camera rate)
awk -v dir="$work/session/frames" '{ printf "%.0f %s/%04d.pgm\n", $2 * 1e9 / 60, dir, $1 }' \
  "$work/session/frames.txt" > "$work/frames.list"
inputs=("$work/session/camera.json" "$work/session/target.json" "$work/session/imu.xbus"
        "$work/session/imu_arrivals.txt" "$work/frames.list")
"$host/fused_replay" "${inputs[@]}" > "$work/host.txt"
"$@" "${inputs[@]}" > "$work/board.txt"
n=$(grep -c '^frame ' "$work/host.txt" || true)
inertial=$(grep -c ' inertial 1 ' "$work/host.txt" || true)
[ "$n" -eq "$frames" ] || { echo "host replay printed $n frames of $frames" >&2; exit 1; }
[ "$inertial" -gt 0 ] || { echo "no pose drawn with the inertial prediction" >&2; exit 1; }
reckoned=$(grep -c ' source dead_reckoning ' "$work/host.txt" || true)
[ "$reckoned" -gt 0 ] || { echo "no pose drawn by dead reckoning" >&2; exit 1; }
if ! cmp "$work/host.txt" "$work/board.txt"; then
  diff -u "$work/host.txt" "$work/board.txt" | head -40
  echo "aarch64 fused poses differ from the host's" >&2
  exit 1
fi
echo "aarch64 fused identity: $n frames, $inertial inertial poses ($reckoned dead-reckoned), $(wc -c < "$work/host.txt") bytes identical"
