# Faults on the camera (sourced by session.sh, so no `exit`; with $1 = results folder, $FW = the program's pid, $MODE):
# 1. the stream stops: vivid drops 100 % of its capture buffers for 2 s (poll timeouts), then resumes;
#    the sequence numbers advance meanwhile, so the resumed stream shows a gap (dropped frames);
# 2. the device vanishes (vivid's Disconnect control: ENODEV on the open file), the module is removed and loaded
#    again (the device returns), the loopback is set up again and frames flow again.
. /hil/lib.sh
R=$1
echo "HIL-UPTIME fault_stop $(uptime_s)"
vivid_feed --set-ctrl 0x00f0f040=100 >>$R/faults.txt 2>&1; sleep 2
vivid_feed --set-ctrl 0x00f0f040=0 >>$R/faults.txt 2>&1; sleep 1
echo "HIL-UPTIME fault_disconnect $(uptime_s)"
vivid_feed --set-ctrl 0x00f0f041=1 >>$R/faults.txt 2>&1; sleep 1
[ "$MODE" = fw ] || { wait $FW; echo "standin grab rc=$? after disconnect" >>$R/faults.txt; }
i=0; until rmmod vivid 2>>$R/faults.txt; do i=$((i+1)); [ $i -ge 20 ] && break; sleep 0.25; done
echo "rmmod_tries=$i" >>$R/faults.txt
insmod /lib/modules/vivid.ko && echo "vivid reloaded" >>$R/faults.txt; sleep 0.5; mdev -s
vivid_feed --setup-only --format $FMT >>$R/faults.txt 2>&1
[ "$MODE" = fw ] || { v4l2_grab --format $FMT --frames 20 >$R/after_reload.jsonl 2>>$R/faults.txt & FW=$!; }
sleep 2.5
echo "HIL-UPTIME fault_reloaded $(uptime_s)"
