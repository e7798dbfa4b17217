# Helpers for the guest scripts (sourced; busybox sh).
dump() { echo "HIL-BEGIN $1"; cat "$2" 2>/dev/null; echo "HIL-END $1"; }
req() { echo "HIL-REQ $*"; }
uptime_s() { cut -d' ' -f1 /proc/uptime; }
# gpio_sim_setup NAME LINES: a gpio-sim chip (out-of-tree module) with LINES lines; line 0 named imu-drdy.
# Sets GSIM_CHIP (gpiochipN) and GSIM_DIR (the sim side: $GSIM_DIR/sim_gpioK/{value,pull}).
gpio_sim_setup() {
  local c=/sys/kernel/config/gpio-sim/$1
  mkdir -p $c/bank0/line0 && echo "$2" >$c/bank0/num_lines && echo imu-drdy >$c/bank0/line0/name && echo 1 >$c/live \
    || { echo "HIL-WARN gpio-sim set-up failed"; return 1; }
  GSIM_CHIP=$(cat $c/bank0/chip_name)
  GSIM_DIR=/sys/devices/platform/$(cat $c/dev_name)/$GSIM_CHIP
}
# sample_line FILE OUT PERIOD_S: appends "uptime value" to OUT whenever FILE's value changes, until killed.
sample_line() {
  local last=x v
  while :; do
    v=$(cat "$1" 2>/dev/null); [ "$v" != "$last" ] && { echo "$(uptime_s) $v" >>"$2"; last=$v; }
    sleep "$3"
  done
}
# sample_pl061_line OFFSET OUT PERIOD_S: as sample_line, for a PL061 line that the program holds as an output
# (the host cannot read PL061 outputs and libgpiod refuses a second request, so debugfs's "out hi|lo" is read).
sample_pl061_line() {
  local base last=x v
  base=$(sed -n 's/.*GPIOs \([0-9]*\)-.*pl061.*/\1/p' /sys/kernel/debug/gpio | head -1)
  while :; do
    v=$(grep "gpio-$((base + $1)) " /sys/kernel/debug/gpio | sed -n 's/.* out \(hi\|lo\).*/\1/p')
    case $v in hi) v=1;; lo) v=0;; *) v=;; esac
    [ -n "$v" ] && [ "$v" != "$last" ] && { echo "$(uptime_s) $v" >>"$2"; last=$v; }
    sleep "$3"
  done
}
