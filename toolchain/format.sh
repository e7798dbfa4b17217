#!/usr/bin/env bash
# clang-format with the repository's .clang-format over every tracked C++ file (git ls-files), in place.
# Usage: toolchain/format.sh [--check] [FILE...]
#   --check  change nothing: list the files that are not formatted and exit 1 if there is any.
#   FILE...  only these files (default: every tracked *.cpp, *.hpp, *.h, *.cc).
# ARREG_CLANG_FORMAT: the clang-format binary. The style is tuned for clang-format 14 (Debian 12); another
# version may format some lines differently.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
case "${1:-}" in -*) echo "usage: $0 [--check] [FILE...]" >&2; exit 2 ;; esac

fmt=${ARREG_CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}
if [ -z "$fmt" ]; then
  echo "format.sh: clang-format not found (Debian package clang-format)" >&2
  exit 2
fi

files=()
if [ $# -gt 0 ]; then
  files=("$@")
elif git -C "$ROOT" rev-parse --git-dir >/dev/null 2>&1; then
  mapfile -t files < <(git -C "$ROOT" ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc' | sed "s|^|$ROOT/|")
else  # an exported source tree: every C++ file but the build and output folders
  mapfile -t files < <(find "$ROOT" \( -path "$ROOT/build" -o -path "$ROOT/out" -o -path "$ROOT/.*" \) -prune -o \
    -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) -print | sort)
fi
if [ ${#files[@]} -eq 0 ]; then echo "format.sh: no C++ files" >&2; exit 2; fi

style="--style=file:$ROOT/.clang-format"
if [ $check -eq 0 ]; then
  printf '%s\n' "${files[@]}" | xargs -d '\n' -P 2 -n 40 "$fmt" "$style" -i
  exit 0
fi

# --dry-run -Werror reports the first unformatted place of each file (--ferror-limit=1); keep the file names.
# One process at a time: parallel ones would interleave their lines (the whole check takes ~2 s).
out=$(printf '%s\n' "${files[@]}" |
  xargs -d '\n' -n 40 "$fmt" "$style" --dry-run -Werror --ferror-limit=1 2>&1) && status=0 || status=$?
bad=$(printf '%s\n' "$out" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' |
  sed "s|^$ROOT/||" | sort -u)
if [ -n "$bad" ]; then
  echo "format.sh: $(printf '%s\n' "$bad" | wc -l) of ${#files[@]} files are not formatted (run toolchain/format.sh):"
  printf '%s\n' "$bad"
  exit 1
fi
if [ "$status" -ne 0 ]; then  # clang-format failed otherwise (a missing file, a bad .clang-format)
  printf '%s\n' "$out" >&2
  exit 2
fi
echo "format.sh: ${#files[@]} files checked, all formatted"
