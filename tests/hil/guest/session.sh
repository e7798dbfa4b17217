# Guest side of the HIL session and fault tests (busybox sh), run by /init. /hil/env sets:
#   ARCH x86|arm64   MODE fw (arreg-fw) | standin (v4l2_grab + busybox, until arreg-fw is in the initramfs)
#   UART /dev/ttyS1|/dev/hvc0   FMT grey|yuyv   IMU_S seconds the host needs to send the IMU bytes
#   FEED_ARGS extra vivid_feed options (faults)   FAULTS guest-side faults run after the session, while the
#   program runs; POST_FAULTS after it stopped (a second run with a changed config)
. /hil/lib.sh
. /hil/env
dmesg -n 1
R=/tmp/r; mkdir -p $R
# ---- GPIO: gpio-sim (x86: gpiochip0) gives the test the other side of every line; arm64 uses the PL061 ----
if [ "$ARCH" = x86 ]; then
  gpio_sim_setup hil 8 || exit 1
  LED=$GSIM_DIR/sim_gpio1/value; IN=$GSIM_DIR/sim_gpio3/pull
  echo pull-down >$IN
else
  mount -t debugfs none /sys/kernel/debug 2>/dev/null
fi
gpiodetect >$R/gpiodetect.txt 2>&1
# ---- camera: vivid loopback set-up (input 3, output 1, loop on, no OSD), then the program captures ----
vivid_feed --setup-only --format $FMT >$R/feed_setup.txt 2>&1 || { dump feed_setup $R/feed_setup.txt; exit 1; }
# Hold the port open for the whole run (a virtio console drops input while no guest file has it open).
exec 3<>$UART
stty -F $UART raw -echo 115200 2>/dev/null
if [ "$MODE" = fw ]; then
  arreg-fw --config /hil/arreg-fw.json >$R/poses.jsonl 2>$R/fw.log &
  FW=$!
else
  v4l2_grab --format $FMT >$R/poses.jsonl 2>$R/fw.log &
  FW=$!
  cat $UART >$R/imu.bin &
  IMUCAT=$!
  gpioset --mode=signal gpiochip0 1=1 2=0 &
  GPIOSET=$!
  [ "$ARCH" = x86 ] && { gpiomon --num-events=4 gpiochip0 0 >$R/edges.txt 2>&1 & }
fi
sleep 1
# ---- LED line, sampled from the other side ----
if [ "$ARCH" = x86 ]; then sample_line $LED $R/led.txt 0.05 & SAMPLER=$!
else sample_pl061_line 1 $R/led.txt 0.05 & SAMPLER=$!; fi
echo "HIL-UPTIME session_start $(uptime_s)"
echo READY >&3
T0=$(cut -d. -f1 /proc/uptime)
vivid_feed --frames /hil/frames.raw --format $FMT --repeat 1 --hold-ms 2500 --wait-captured $R/poses.jsonl $FEED_ARGS >$R/feed.txt 2>&1 &
FEED=$!
# Input edges: the test drives the input line (gpio-sim pull on x86, PL061 line 3 via system_powerdown on arm64).
sleep 1
if [ "$ARCH" = x86 ]; then
  for p in pull-up pull-down pull-up pull-down; do echo $p >$GSIM_DIR/sim_gpio3/pull; [ "$MODE" = fw ] || echo $p >$GSIM_DIR/sim_gpio0/pull; sleep 0.2; done
else
  req powerdown; sleep 0.5; req powerdown
fi
# The screen dump while the last (registered) frame is held.
while ! grep -q holding $R/feed.txt 2>/dev/null; do sleep 0.2; kill -0 $FEED 2>/dev/null || break; done
sleep 1
[ "$MODE" = fw ] || { dd if=/dev/zero bs=1024 count=1 2>/dev/null | tr '\000' '\377' >/tmp/white; i=0; while [ $i -lt 1200 ]; do cat /tmp/white; i=$((i+1)); done >/dev/fb0 2>/dev/null; }
[ -e /dev/fb0 ] && { req screendump registered; sleep 1; }
wait $FEED; echo "feed_rc=$?" >>$R/feed.txt
echo "HIL-UPTIME feed_done $(uptime_s)"
# Wait until the host has sent every IMU byte (it starts at READY; IMU_S computed from the baud rate).
while [ $(( $(cut -d. -f1 /proc/uptime) - T0 )) -lt $((IMU_S + 1)) ]; do sleep 0.5; done
export FW MODE FMT
for f in $FAULTS; do . /hil/fault_$f.sh $R; done
# The sampler stops first: when the program exits, gpio-sim's line falls back to its pull.
[ -n "$SAMPLER" ] && kill $SAMPLER
kill -TERM $FW; wait $FW; echo "fw_rc=$?" >>$R/fw.log
for f in $POST_FAULTS; do . /hil/fault_$f.sh $R; done
[ -n "$IMUCAT" ] && { kill $IMUCAT; wc -c <$R/imu.bin >$R/imu_bytes.txt; md5sum $R/imu.bin >>$R/imu_bytes.txt; }
[ -n "$GPIOSET" ] && kill $GPIOSET
[ -e /sys/kernel/debug/gpio ] && cat /sys/kernel/debug/gpio >$R/debug_gpio.txt
for f in $R/*; do [ "${f##*.}" = bin ] || dump "$(basename $f)" $f; done
