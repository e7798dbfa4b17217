# Guest side of hil.x86_device (busybox sh), run by /init: hal_linux_device_test against the drivers /init loaded
# (vivid, gpio-sim, bochs-drm's /dev/fb0), with each device named explicitly so none falls back to a default.
# The program's exit code is the script's: 77 (every test skipped) is a failure on the host side.
. /hil/lib.sh
dmesg -n 1
R=/tmp/r; mkdir -p $R
gpio_sim_setup hil 8 || exit 1
for d in /dev/video0 /dev/$GSIM_CHIP /dev/fb0; do [ -e $d ] || echo "HIL-WARN $d absent"; done
echo "HIL-UPTIME device_start $(uptime_s)"
rc=0
ARREG_TEST_VIDEO=/dev/video0 ARREG_TEST_GPIOCHIP=$GSIM_CHIP ARREG_TEST_GPIO_OUT=1 ARREG_TEST_FB=/dev/fb0 \
  hal_linux_device_test >$R/device_test.log 2>&1 || rc=$?
echo "HIL-UPTIME device_done $(uptime_s)"
echo "rc=$rc" >>$R/device_test.log
dump device_test.log $R/device_test.log
exit $rc
