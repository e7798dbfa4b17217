#!/usr/bin/env bash
# Builds a guest initramfs (newc cpio, gzip -1) for a HIL VM.
#
#   mkinitramfs.sh --arch amd64|arm64 --kdir DIR --kver KVER --busybox FILE --out FILE.gz
#                  [--module NAME]... [--ko FILE]... [--bin FILE[:DEST]]... [--file SRC:DEST]... [--tree DIR]...
#
# --module NAME  a module of the kernel in DIR/lib/modules/KVER; its dependencies come first, in the order
#                modules.dep gives (written by `busybox depmod`); /etc/modules.order lists the load order
# --ko FILE      an out-of-tree module, loaded after the others (gpio-sim built by prepare.sh)
# --bin FILE     an ELF program: copied with its interpreter and every shared library it needs (DT_NEEDED,
#                resolved recursively in the arch's multiarch folders, readelf so it works for a foreign arch)
# --tree DIR     a folder copied as the root (e.g. the arm64 package's contents from dpkg-deb -x); its ELF files
#                get their libraries resolved too
# --file SRC:DEST any file; /init is the guest script tests/hil/guest/init.sh unless one is given
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ARCH= KDIR= KVER= BUSYBOX= OUT=; MODS=(); KOS=(); BINS=(); FILES=(); TREES=()
while [ $# -gt 0 ]; do
  case $1 in
    --arch) ARCH=$2;; --kdir) KDIR=$2;; --kver) KVER=$2;; --busybox) BUSYBOX=$2;; --out) OUT=$2;;
    --module) MODS+=("$2");; --ko) KOS+=("$2");; --bin) BINS+=("$2");; --file) FILES+=("$2");; --tree) TREES+=("$2");;
    *) echo "mkinitramfs: unknown option $1" >&2; exit 2;;
  esac; shift 2
done
[ -n "$ARCH" ] && [ -n "$KDIR" ] && [ -n "$KVER" ] && [ -n "$BUSYBOX" ] && [ -n "$OUT" ] || { echo "mkinitramfs: missing option" >&2; exit 2; }
case $ARCH in
  amd64) TRIPLE=x86_64-linux-gnu;; arm64) TRIPLE=aarch64-linux-gnu;; *) echo "mkinitramfs: arch $ARCH?" >&2; exit 2;;
esac
LIBDIRS=("/lib/$TRIPLE" "/usr/lib/$TRIPLE" "/usr/$TRIPLE/lib")
ROOT=$(mktemp -d "${OUT%.gz}.root.XXXXXX"); trap 'rm -rf "$ROOT"' EXIT
mkdir -p "$ROOT"/{bin,sbin,dev,proc,sys,tmp,etc,run,mnt,usr/bin,usr/sbin,lib/modules}
cp "$BUSYBOX" "$ROOT/bin/busybox"

# ---- modules, dependencies first ----
MDIR=$KDIR/lib/modules/$KVER
declare -A SEEN=()
ORDER=()
add_module_path() {  # path relative to $MDIR (kernel/...ko)
  local rel=$1 dep deps
  [ -n "${SEEN[$rel]:-}" ] && return 0
  SEEN[$rel]=1
  deps=$(grep -m1 "^$rel:" "$MDIR/modules.dep" | cut -d: -f2)
  # modules.dep lists a module's dependencies with the deepest last: load them from the end.
  for dep in $(printf '%s\n' $deps | tac); do add_module_path "$dep"; done
  ORDER+=("$rel")
}
for m in "${MODS[@]}"; do
  n=${m//_/[-_]}
  rel=$(grep -E -m1 "(^|/)$n\.ko(\.xz|\.zst)?:" "$MDIR/modules.dep" | cut -d: -f1 || true)
  [ -n "$rel" ] || { echo "mkinitramfs: module $m not in $MDIR/modules.dep (built in?)" >&2; continue; }
  add_module_path "$rel"
done
: >"$ROOT/etc/modules.order"
for rel in "${ORDER[@]}"; do
  cp "$MDIR/$rel" "$ROOT/lib/modules/"; echo "/lib/modules/$(basename "$rel")" >>"$ROOT/etc/modules.order"
done
for ko in "${KOS[@]}"; do cp "$ko" "$ROOT/lib/modules/"; echo "/lib/modules/$(basename "$ko")" >>"$ROOT/etc/modules.order"; done

# ---- ELF programs and their libraries ----
declare -A LIBSEEN=()
find_lib() { local d; for d in "${LIBDIRS[@]}"; do [ -e "$d/$1" ] && { echo "$d/$1"; return 0; }; done; return 1; }
copy_libs() {  # copy_libs ELF: its interpreter and DT_NEEDED, recursively
  local elf=$1 interp lib path
  interp=$(readelf -lW "$elf" 2>/dev/null | sed -n 's/.*Requesting program interpreter: \(.*\)]/\1/p')
  if [ -n "$interp" ] && [ ! -e "$ROOT$interp" ]; then
    mkdir -p "$ROOT$(dirname "$interp")"; cp -L "$(find_lib "$(basename "$interp")" || echo "$interp")" "$ROOT$interp"
  fi
  for lib in $(readelf -dW "$elf" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ -n "${LIBSEEN[$lib]:-}" ] && continue; LIBSEEN[$lib]=1
    path=$(find_lib "$lib") || { echo "mkinitramfs: $elf needs $lib, not found for $ARCH" >&2; exit 1; }
    mkdir -p "$ROOT/lib/$TRIPLE"; cp -L "$path" "$ROOT/lib/$TRIPLE/$lib"
    copy_libs "$path"
  done
}
is_elf() { [ "$(head -c4 "$1" 2>/dev/null | od -An -c | tr -d ' ')" = '177ELF' ]; }
for t in "${TREES[@]}"; do
  cp -a "$t/." "$ROOT/"
  while IFS= read -r f; do is_elf "$f" && copy_libs "$f"; done < <(find "$t" -type f)
done
for b in "${BINS[@]}"; do
  src=${b%%:*}; dst=/usr/bin/$(basename "$src"); [[ $b == *:* ]] && dst=${b#*:}
  mkdir -p "$ROOT$(dirname "$dst")"; cp -L "$src" "$ROOT$dst"; copy_libs "$src"
done
for f in "${FILES[@]}"; do
  src=${f%%:*}; dst=${f#*:}; mkdir -p "$ROOT$(dirname "$dst")"; cp -L "$src" "$ROOT$dst"
done
[ -e "$ROOT/init" ] || cp "$HERE/guest/init.sh" "$ROOT/init"
chmod +x "$ROOT/init"
(cd "$ROOT" && find . | busybox cpio -o -H newc -R 0:0 2>/dev/null | gzip -1) >"$OUT"
echo "mkinitramfs: $OUT $(du -h "$OUT" | cut -f1) ($(wc -l <"$ROOT/etc/modules.order") modules)" >&2
