# The GPIO chip named in the config is absent and the display cannot be opened: arreg-fw reports both and runs
# (a second, short run beside the first one's end; the camera is vivid's test pattern by now).
. /hil/lib.sh
R=$1
[ "$MODE" = fw ] || exit 0
sed -e 's/"chip": "gpiochip0"/"chip": "gpiochip9"/g' -e 's#/dev/fb0#/dev/fb9#' /hil/arreg-fw.json >/hil/absent.json
cp /hil/camera.json /hil/target.json /tmp/ 2>/dev/null
arreg-fw --config /hil/absent.json --max-frames 30 >$R/absent_poses.jsonl 2>$R/absent.log; echo "rc=$?" >>$R/absent.log
