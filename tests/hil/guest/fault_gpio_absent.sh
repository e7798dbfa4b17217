# The GPIO chip named in the config is absent and the display cannot be opened: arreg-fw reports both and runs
# (a second, short run after the first one stopped; the camera shows vivid's test pattern by now).
# Sourced by session.sh ($1 = results folder): no `exit` here.
if [ "$MODE" = fw ]; then
  sed -e 's/"chip": "gpiochip0"/"chip": "gpiochip9"/g' -e 's#/dev/fb0#/dev/fb9#' /hil/arreg-fw.json >/hil/absent.json
  arreg-fw --config /hil/absent.json --max-frames 30 >$1/absent_poses.jsonl 2>$1/absent.log; echo "rc=$?" >>$1/absent.log
fi
