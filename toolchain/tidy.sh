#!/usr/bin/env bash
# clang-tidy with the repository's .clang-tidy over the translation units of firmware/, hal/ and io/ in
# BUILD_DIR/compile_commands.json (a GCC host build: the top-level CMakeLists exports it).
# Usage: toolchain/tidy.sh BUILD_DIR [DIR...]   (DIRs relative to the repository root; default: firmware hal io)
# Exit 0 when every file passes, 1 when a check fails or a file does not parse, 2 on a usage error.
# ARREG_TIDY_JOBS: files checked in parallel (default 2); ARREG_CLANG_TIDY: the clang-tidy binary.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ $# -lt 1 ] || [ ! -f "$1/compile_commands.json" ]; then
  echo "usage: $0 BUILD_DIR [DIR...]  (BUILD_DIR holding compile_commands.json)" >&2
  exit 2
fi
BUILD=$(cd "$1" && pwd)
shift
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || dirs=(firmware hal io)
jobs=${ARREG_TIDY_JOBS:-2}

tidy=${ARREG_CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || true)}
if [ -z "$tidy" ]; then
  echo "tidy.sh: clang-tidy not found (Debian package clang-tidy)" >&2
  exit 2
fi

tmp=$(mktemp -d)
mkdir "$tmp/log"
trap 'rm -rf "$tmp"' EXIT

# A copy of the database with only the chosen folders' files, and without what clang does not take: GCC-only
# options (the stack-usage reports, per-file optimiser switches) and -Werror (clang's own extra warnings are not
# the build's contract; .clang-tidy's WarningsAsErrors says what fails).
python3 - "$BUILD/compile_commands.json" "$tmp/compile_commands.json" "$ROOT" "${dirs[@]}" <<'EOF'
import json, os, shlex, sys
src, dst, root, dirs = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
prefixes = tuple(os.path.join(root, d) + os.sep for d in dirs)
gcc_only = ("-fstack-usage", "-fcallgraph-info", "-fno-tree-slp-vectorize", "-fno-tree-vectorize")
kept = []
for e in json.load(open(src)):
    path = os.path.normpath(os.path.join(e["directory"], e["file"]))
    if not path.startswith(prefixes):
        continue
    args = e["arguments"] if "arguments" in e else shlex.split(e["command"])
    args = [a for a in args if a != "-Werror" and not a.startswith(gcc_only)]
    kept.append({"directory": e["directory"], "file": path, "arguments": args})
if not kept:
    print("tidy.sh: no translation unit of %s in %s" % (" ".join(dirs), src), file=sys.stderr)
    sys.exit(2)
json.dump(kept, open(dst, "w"), indent=1)
open(os.path.join(os.path.dirname(dst), "files"), "w").write("".join(e["file"] + "\n" for e in kept))
print("tidy.sh: %d translation units of %s" % (len(kept), " ".join(dirs)), file=sys.stderr)
EOF

# Headers are checked where a checked file includes them, only our own folders' (Eigen, the C++ library and the
# kernel headers are system headers and never reported).
dirs_re=$(IFS='|'; echo "${dirs[*]}")
start=$(date +%s)
status=0
# One clang-tidy a file, $jobs at a time, each into its own log (printed in file order afterwards).
# shellcheck disable=SC2016
xargs -d '\n' -P "$jobs" -I{} sh -c \
  'log="$2/log/$(echo "$4" | tr / _)"; "$1" -p "$2" --quiet --header-filter="$3" \
     --extra-arg=-Wno-unknown-warning-option "$4" >"$log" 2>&1 || { echo "$4" >"$log.failed"; exit 1; }' \
  sh "$tidy" "$tmp" "^$ROOT/($dirs_re)/" {} <"$tmp/files" || status=1
# Each finding once (a header's is in the log of every file that includes it), in file order.
python3 - "$tmp/log" <<'EOF'
import os, re, sys
noise = re.compile(r"^(\d+ warnings?( and \d+ errors?)? generated|\d+ errors? generated|Suppressed \d+ warnings"
                   r"|Use -header-filter|Use -system-headers)")
start = re.compile(r"^\S+:\d+:\d+: (warning|error): ")
seen = set()
for name in sorted(os.listdir(sys.argv[1])):
    if name.endswith(".failed"):
        continue
    blocks, cur = [], []
    for line in open(os.path.join(sys.argv[1], name), errors="replace").read().splitlines():
        if noise.match(line):
            continue
        if start.match(line) and cur:
            blocks.append(cur)
            cur = []
        cur.append(line)
    if cur:
        blocks.append(cur)
    for b in blocks:
        text = "\n".join(b)
        if text not in seen:
            seen.add(text)
            print(text)
EOF
n_failed=$(find "$tmp/log" -name '*.failed' | wc -l)
echo "tidy.sh: $(wc -l <"$tmp/files") files, $n_failed failed, $(($(date +%s) - start)) s" >&2
exit $status
