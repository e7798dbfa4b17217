#!/usr/bin/env bash
# One HIL test: builds the guest initramfs, boots the VM (tests/hil/vm.py), checks the results (tests/hil/check.py).
#   run_test.sh prepare | x86_session | arm64_session | x86_faults | arm64_faults | x86_device
# Environment (set by tests/hil/CMakeLists.txt): ARREG_HIL_CACHE, ARREG_HIL_WORK, ARREG_HIL_BIN, ARREG_HIL_FW
# (host arreg-fw, may be empty), ARREG_HIL_ARREG (host arreg, for `arreg poses`), ARREG_HIL_DEVICE_TEST (host
# hal_linux_device_test), ARREG_HIL_BOARD_DIR, ARREG_ROOT.
# Exit 0 pass, 1 fail, 77 skip (no qemu-system or no kernel image). Logs stay in $ARREG_HIL_WORK/<test>/.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TEST=$1
WORK=$ARREG_HIL_WORK; SESSION=$WORK/session; BIN=$ARREG_HIL_BIN
log() { printf '[hil %s] %s\n' "$TEST" "$*" >&2; }
SCENARIO=$ARREG_ROOT/sim/scenarios/pc_short.json
STRIDE=3      # every 3rd frame of the 6 s, 60 Hz cut: 120 frames, both patterns, a stretch without targets
BAUD_BPS=11520  # 115200 baud 8N1

prepare() {
  bash "$HERE/prepare.sh" "$ARREG_HIL_CACHE"  # exits 77 itself when qemu or the kernel cannot be had
  if [ ! -f "$SESSION/.done" ] || [ "$SCENARIO" -nt "$SESSION/.done" ] || [ "$BIN/hil_session_export" -nt "$SESSION/.done" ]; then
    rm -rf "$SESSION"
    "$BIN/hil_session_export" --scenario "$SCENARIO" --out "$SESSION" --stride $STRIDE
    touch "$SESSION/.done"
  fi
  # The host reference: `arreg poses` (contract) over the same frames, when this build has it.
  rm -f "$SESSION/reference.jsonl"
  if [ -n "${ARREG_HIL_ARREG:-}" ] && "$ARREG_HIL_ARREG" poses --help >/dev/null 2>&1; then
    "$ARREG_HIL_ARREG" poses --camera "$SESSION/camera.json" --target "$SESSION/target.json" \
      "$SESSION"/frames/*.pgm >"$SESSION/reference.jsonl"
    log "host reference: $(wc -l <"$SESSION/reference.jsonl") pose lines"
  else
    log "no 'arreg poses' in this build: the VM tests check frame hashes only"
  fi
}

# fw_config FILE GPIOCHIP: the arreg-fw config of the contract for the guest
fw_config() {
  local uart=/dev/ttyS1; [ "$ARCH" = arm64 ] && uart=/dev/hvc0
  cat >"$1" <<JSON
{
  "camera": {"device": "/dev/video0", "input": 3, "format": "$FMT", "width": 640, "height": 480, "fps": 60, "buffers": 2},
  "intrinsics": "camera.json",
  "target": "target.json",
  "imu": {"port": "$uart", "baud": 115200, "protocol": "xbus"},
  "gpio": {"status_led": {"chip": "$2", "line": 1}, "camera_trigger": {"chip": "$2", "line": 2},
           "input": {"chip": "$2", "line": 3}},
  "display": {"devices": ["/dev/fb0"], "layout": "side_by_side"},
  "log": {"stats_every_frames": 60}
}
JSON
}

vm_test() {  # vm_test ARCH KIND(session|faults)
  ARCH=$1; local kind=$2 d=$WORK/$TEST
  # shellcheck disable=SC1091
  source "$ARREG_HIL_CACHE/env.sh"
  rm -rf "$d"; mkdir -p "$d/guest"
  FMT=grey
  local mode=standin fw="" tree="" kdir kernel busybox arch_deb tools=$BIN uart_dev=/dev/ttyS1 gsim
  if [ "$ARCH" = x86 ]; then
    kdir=$HIL_KDIR_AMD64; kernel=$HIL_KERNEL_AMD64; busybox=$(command -v busybox); arch_deb=amd64; gsim=$HIL_GSIM_AMD64
    [ -n "${ARREG_HIL_FW:-}" ] && [ -x "$ARREG_HIL_FW" ] && { mode=fw; fw=$ARREG_HIL_FW; }
  else
    [ "$HIL_HAVE_ARM64" = 1 ] || { log "SKIP: no arm64 kernel or qemu-system-aarch64"; exit 77; }
    kdir=$HIL_KDIR_ARM64; kernel=$HIL_KERNEL_ARM64; busybox=$HIL_BUSYBOX_ARM64; arch_deb=arm64; gsim=""
    tools=$BIN/arm64; uart_dev=/dev/hvc0
    # The arm64 package of the board build: made here with CPack when the board build has arreg-fw but the
    # package test (board ctest, after this one in test.sh) has not written it yet.
    local bd=$ARREG_HIL_BOARD_DIR
    if [ -x "$bd/bin/arreg-fw" ] && [ -f "$bd/CPackConfig.cmake" ] && \
       [ -z "$(find "$bd" -maxdepth 1 -name 'arreg-fw_*_arm64.deb' -newer "$bd/bin/arreg-fw" 2>/dev/null)" ]; then
      (cd "$bd" && cpack --config CPackConfig.cmake >/dev/null) || log "cpack in $bd failed"
    fi
    local deb; deb=$(ls -t "$bd"/arreg-fw_*_arm64.deb 2>/dev/null | head -1 || true)
    # No stand-in on arm64: the board build is what these tests are for, so its absence fails at once.
    [ -n "$deb" ] || { log "FAILED: no board package $bd/arreg-fw_*_arm64.deb$([ -x "$bd/bin/arreg-fw" ] || \
      echo " and no $bd/bin/arreg-fw"): build it with \`cmake --build --preset board-aarch64\`"; exit 1; }
    mode=fw; dpkg-deb -x "$deb" "$d/pkg"; tree=$d/pkg; log "arm64 package: $deb"
  fi
  [ -f "$SESSION/reference.jsonl" ] || [ $mode = standin ] || { log "arreg-fw present but no host reference"; exit 1; }
  local imu=$SESSION/imu.xbus; [ "$kind" = faults ] && imu=$SESSION/imu_faults.xbus
  local imu_s; imu_s=$(( $(stat -c %s "$imu") / BAUD_BPS + 1 ))
  local gpiochip=gpiochip0
  fw_config "$d/guest/arreg-fw.json" $gpiochip
  local feed_args="" faults="" post_faults=""
  if [ "$kind" = faults ]; then
    feed_args="--count 100 --pause-at 60 --pause-ms 2500 --skip 90"
    faults="vivid_reload"
    post_faults="gpio_absent"
  fi
  cat >"$d/guest/env" <<ENV
ARCH=$ARCH
MODE=$mode
UART=$uart_dev
FMT=$FMT
IMU_S=$imu_s
FEED_ARGS="$feed_args"
FAULTS="$faults"
POST_FAULTS="$post_faults"
ENV
  local args=(--arch "$arch_deb" --kdir "$kdir" --kver "$HIL_KV-$arch_deb" --busybox "$busybox"
    --out "$d/initrd.gz" --module configfs --module vivid --module bochs
    --bin "$tools/vivid_feed" --bin "$tools/v4l2_grab"
    --file "$HERE/guest/lib.sh:/hil/lib.sh" --file "$HERE/guest/session.sh:/hil/run.sh" --file "$d/guest/env:/hil/env"
    --file "$d/guest/arreg-fw.json:/hil/arreg-fw.json" --file "$SESSION/camera.json:/hil/camera.json"
    --file "$SESSION/target.json:/hil/target.json" --file "$SESSION/frames.raw:/hil/frames.raw")
  for f in "$HERE"/guest/fault_*.sh; do [ -e "$f" ] && args+=(--file "$f:/hil/$(basename "$f")"); done
  [ -n "$gsim" ] && args+=(--ko "$gsim")
  [ "$ARCH" = arm64 ] && args+=(--module virtio_mmio --module virtio_console)
  if [ "$ARCH" = x86 ]; then
    for t in gpiodetect gpioset gpiomon gpioget; do args+=(--bin "$ARREG_HIL_CACHE/gpiod-amd64/usr/bin/$t"); done
  else
    for t in gpiodetect gpioset gpiomon gpioget; do args+=(--bin "$HIL_GPIOD_ARM64/$t"); done
  fi
  [ -n "$fw" ] && args+=(--bin "$fw:/usr/bin/arreg-fw")
  [ -n "$tree" ] && args+=(--tree "$tree")
  bash "$HERE/mkinitramfs.sh" "${args[@]}"
  log "mode $mode, IMU $(stat -c %s "$imu") bytes ($imu_s s at $BAUD_BPS B/s)"
  local rc=0
  python3 "$HERE/vm.py" --arch "${ARCH/amd64/x86}" --kernel "$kernel" --initrd "$d/initrd.gz" --workdir "$d/vm" \
    --fb --timeout 280 ${ARREG_HIL_ICOUNT:+--icount $ARREG_HIL_ICOUNT} --uart-file "$imu" --uart-rate $BAUD_BPS || rc=$?
  python3 "$HERE/check.py" --kind "$kind" --mode $mode --arch "$ARCH" --session "$SESSION" --vm "$d/vm" \
    --imu "$imu" || rc=1
  [ $rc = 0 ] || log "FAILED: logs in $d/vm (console.log, out/, result.json)"
  return $rc
}

# hal_linux_device_test in the x86 VM against vivid, gpio-sim and bochs-drm's fb0 (tests/hil/guest/device.sh).
device_test() {
  local d=$WORK/$TEST prog=${ARREG_HIL_DEVICE_TEST:-}
  [ -n "$prog" ] && [ -x "$prog" ] || \
    { log "FAILED: no hal_linux_device_test at '$prog' (build the target hal_linux_device_test)"; exit 1; }
  # shellcheck disable=SC1091
  source "$ARREG_HIL_CACHE/env.sh"
  [ -n "$HIL_GSIM_AMD64" ] || \
    { log "FAILED: no gpio-sim module for amd64 (see $ARREG_HIL_CACHE/gsim-amd64/build.log)"; exit 1; }
  rm -rf "$d"; mkdir -p "$d"
  bash "$HERE/mkinitramfs.sh" --arch amd64 --kdir "$HIL_KDIR_AMD64" --kver "$HIL_KV-amd64" \
    --busybox "$(command -v busybox)" --out "$d/initrd.gz" --module configfs --module vivid --module bochs --ko "$HIL_GSIM_AMD64" --bin "$prog" \
    --file "$HERE/guest/lib.sh:/hil/lib.sh" --file "$HERE/guest/device.sh:/hil/run.sh"
  local rc=0
  python3 "$HERE/vm.py" --arch x86 --kernel "$HIL_KERNEL_AMD64" --initrd "$d/initrd.gz" --workdir "$d/vm" --fb \
    --timeout 280 || rc=$?
  python3 "$HERE/check.py" --kind device --vm "$d/vm" || rc=1
  [ $rc = 0 ] || log "FAILED: logs in $d/vm (console.log, out/, result.json)"
  return $rc
}

case $TEST in
  prepare) prepare;;
  x86_session) vm_test x86 session;;
  arm64_session) vm_test arm64 session;;
  x86_faults) vm_test x86 faults;;
  arm64_faults) vm_test arm64 faults;;
  x86_device) device_test;;
  *) echo "run_test.sh: unknown test $TEST" >&2; exit 2;;
esac
