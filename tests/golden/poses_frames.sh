#!/usr/bin/env bash
# `arreg poses` (the host reference for arreg-fw's pose line) over the golden frames, checked against an independent
# reading of the same frames: frame_hash = FNV-1a 64 of the PGM's pixel bytes computed here in Python, cccs and
# every target's pattern, R and t equal to what `arreg detect` prints for the frame (same decimals), targets
# sorted by pattern id, and the exact key order and spacing of the contract.
# usage: poses_frames.sh HOST_BIN_DIR OUT_DIR DATA_DIR
set -euo pipefail
bin=$1 out=$2 data=$3
bash "$(dirname "$0")/make_golden_frames.sh" "$bin" "$out/frames" >/dev/null
mapfile -t files < <(find "$out/frames" -name '*.pgm' | sort)
"$bin/arreg" detect --camera "$data/camera_default.json" --target "$data/target_default.json" "${files[@]}" > "$out/detect.jsonl"
"$bin/arreg" poses --camera "$data/camera_default.json" --target "$data/target_default.json" "${files[@]}" > "$out/poses.jsonl"
python3 - "$out/detect.jsonl" "$out/poses.jsonl" "${files[@]}" <<'PY'
import json, re, sys
detect = [json.loads(l) for l in open(sys.argv[1])]
poses_text = open(sys.argv[2]).read().splitlines()
frames = sys.argv[3:]
assert len(detect) == len(poses_text) == len(frames), (len(detect), len(poses_text), len(frames))
num = r'-?[0-9]+\.[0-9]+'
row = r'\[%s,%s,%s\]' % (num, num, num)
target = r'\{"pattern":"[^"]+","R":\[%s,%s,%s\],"t":%s\}' % (row, row, row, row)
shape = re.compile(r'^\{"frame_hash":"[0-9a-f]{16}","cccs":[0-9]+,"targets":\[(%s(,%s)*)?\]\}$' % (target, target))
def fnv(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h
def pgm_pixels(path):
    raw = open(path, 'rb').read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval (no comments in our frames)
        while raw[pos:pos+1].isspace(): pos += 1
        start = pos
        while not raw[pos:pos+1].isspace(): pos += 1
        fields.append(raw[start:pos])
    w, h = int(fields[1]), int(fields[2])
    return raw[pos+1:pos+1+w*h]
targets_seen = 0
for d, text, path in zip(detect, poses_text, frames):
    assert shape.match(text), text
    p = json.loads(text)
    assert p["frame_hash"] == "%016x" % fnv(pgm_pixels(path)), path
    assert p["cccs"] == len(d["cccs"]), path
    want = sorted(((t["pattern"], t["R"], t["t"]) for t in d["targets"]), key=lambda x: x[0])
    got = [(t["pattern"], t["R"], t["t"]) for t in p["targets"]]
    assert got == want, (path, got, want)
    targets_seen += len(got)
assert targets_seen >= 10, targets_seen  # the golden set shows 15 targets (A, B, both; none on clutter_only)
print("poses: %d frames, %d targets, hashes and poses agree with arreg detect" % (len(frames), targets_seen))
PY
