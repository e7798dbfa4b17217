#!/bin/busybox sh
# /init of every HIL guest: mounts, loads the modules in /etc/modules.order (each line: path [params]), runs the
# test's guest script /hil/run.sh and powers off. Messages to the host on the console (tests/hil/vm.py reads them):
#   HIL-REQ <what> <arg>    the host acts (screendump, powerdown = PL061 line 3 pulse, uart = start the IMU feed)
#   HIL-BEGIN <name> / HIL-END <name>   a file's contents;   HIL-EXIT <rc>   the script's exit code
/bin/busybox --install -s
export PATH=/usr/bin:/bin:/usr/sbin:/sbin
mount -t proc proc /proc; mount -t sysfs sysfs /sys; mount -t devtmpfs devtmpfs /dev 2>/dev/null
mkdir -p /dev/pts; mount -t devpts devpts /dev/pts; mount -t tmpfs tmpfs /tmp
echo "HIL-UPTIME init $(cut -d' ' -f1 /proc/uptime)"
while read -r ko params; do
  [ -n "$ko" ] && { insmod "$ko" $params || echo "HIL-WARN insmod $ko failed"; }
done </etc/modules.order
grep -q configfs /proc/filesystems && mount -t configfs none /sys/kernel/config
mdev -s 2>/dev/null
echo "HIL-UPTIME modules $(cut -d' ' -f1 /proc/uptime)"
rc=0; sh /hil/run.sh || rc=$?
echo "HIL-EXIT $rc"
sync; poweroff -f
