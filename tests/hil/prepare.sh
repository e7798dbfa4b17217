#!/usr/bin/env bash
# HIL set-up: fetches Debian's own kernels and the guest-side pieces with `apt-get download` and builds gpio-sim
# out of tree, all into a cache folder (default build/hil-cache) so a re-run downloads nothing. Installs nothing
# into the host (toolchain/setup.sh does that). Writes $CACHE/env.sh with the paths the VM scripts use.
#
#   tests/hil/prepare.sh [CACHE_DIR]      exit 0 ready, 77 when a kernel image or qemu-system cannot be had
#
# The kernel ABI is taken from `apt-cache depends linux-image-amd64`, so a newer point release needs no edit.
# gpio-sim is not enabled in any Debian kernel; it is compiled from the matching linux-source with irq_sim.c
# bundled in (the kernel has no CONFIG_IRQ_SIM) and one call patched: irq_to_desc() is not exported to modules.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CACHE=${1:-${ARREG_HIL_CACHE:-$HERE/../../build/hil-cache}}
mkdir -p "$CACHE" && CACHE=$(cd "$CACHE" && pwd)
log() { printf '[hil-prepare] %s\n' "$*" >&2; }
skip() { log "SKIP: $*"; exit 77; }

command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 not installed (toolchain/setup.sh installs it)"
command -v busybox >/dev/null || skip "busybox not installed (busybox-static)"

# One lock: two tests may start preparing at once under ctest -j.
exec 9>"$CACHE/.lock"; flock 9
[ -f "$CACHE/env.sh" ] && [ -f "$CACHE/.done" ] && { log "cache ready: $CACHE"; exit 0; }

KV=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/.*Depends: linux-image-\(.*\)-amd64$/\1/p' | head -1)
[ -n "$KV" ] || skip "apt-cache knows no linux-image-amd64 (run apt-get update)"
KMAJ=$(printf '%s' "$KV" | cut -d- -f1 | cut -d. -f1,2)      # 6.1.0-58 -> 6.1
log "kernel ABI $KV (source linux-source-$KMAJ)"

fetch() {  # fetch PKG...: apt-get download into $CACHE/debs unless already there
  mkdir -p "$CACHE/debs"; local p
  for p in "$@"; do
    local base=${p%%:*} arch=amd64
    [[ $p == *:* ]] && arch=${p##*:}
    compgen -G "$CACHE/debs/${base}_*_${arch}.deb" >/dev/null || compgen -G "$CACHE/debs/${base}_*_all.deb" >/dev/null \
      || (cd "$CACHE/debs" && apt-get download -q "$p" >&2) || return 1
  done
}
unpack() {  # unpack DIR PKG...: dpkg-deb -x each package's deb into DIR
  local dir=$1; shift; mkdir -p "$dir"; local p
  for p in "$@"; do
    local base=${p%%:*} arch=amd64
    [[ $p == *:* ]] && arch=${p##*:}
    local deb; deb=$(compgen -G "$CACHE/debs/${base}_*_${arch}.deb" || compgen -G "$CACHE/debs/${base}_*_all.deb")
    dpkg-deb -x "$deb" "$dir"
  done
}

fetch "linux-image-$KV-amd64" || skip "cannot download linux-image-$KV-amd64"
fetch "linux-headers-$KV-amd64" "linux-headers-$KV-common" "linux-kbuild-$KMAJ" "linux-source-$KMAJ" gpiod
HAVE_ARM=0
# Not `dpkg ... | grep -q`: dpkg writes one line at a time, and under pipefail a grep that quits at the first match
# makes dpkg's next write a SIGPIPE, so the test fails on a loaded machine.
if grep -qx arm64 <<<"$(dpkg --print-foreign-architectures)" && command -v qemu-system-aarch64 >/dev/null; then
  fetch "linux-image-$KV-arm64:arm64" "linux-headers-$KV-arm64:arm64" "busybox-static:arm64" "gpiod:arm64" && HAVE_ARM=1
fi

log "unpacking kernels"
rm -rf "$CACHE/k-amd64" "$CACHE/k-arm64" "$CACHE/src" "$CACHE/bb-arm64" "$CACHE/gpiod-amd64"
unpack "$CACHE/k-amd64" "linux-image-$KV-amd64"
unpack "$CACHE/gpiod-amd64" gpiod    # the libgpiod 1.6 tools for the x86 guest (libgpiod2 comes from the host)
busybox depmod -b "$CACHE/k-amd64" "$KV-amd64"
if [ $HAVE_ARM = 1 ]; then
  unpack "$CACHE/k-arm64" "linux-image-$KV-arm64:arm64"
  busybox depmod -b "$CACHE/k-arm64" "$KV-arm64"
  unpack "$CACHE/bb-arm64" "busybox-static:arm64" "gpiod:arm64"
fi

build_gpio_sim() {  # build_gpio_sim ARCH: gpio-sim-oot.ko into $CACHE/gsim-ARCH
  local arch=$1 out=$CACHE/gsim-$1 hdr
  rm -rf "$out"; mkdir -p "$out/mod"
  unpack "$out/root" "linux-headers-$KV-common" "linux-kbuild-$KMAJ"
  if [ "$arch" = amd64 ]; then unpack "$out/root" "linux-headers-$KV-amd64"; else
    unpack "$out/root" "linux-headers-$KV-arm64:arm64"; fi
  hdr=$out/root/usr/src/linux-headers-$KV-$arch
  sed -i "s#/usr/src/#$out/root/usr/src/#" "$hdr/Makefile"
  cp "$CACHE/src/drivers/gpio/gpio-sim.c" "$CACHE/src/drivers/gpio/gpiolib.h" "$CACHE/src/kernel/irq/irq_sim.c" "$out/mod/"
  sed -i 's/handle_simple_irq(irq_to_desc(irqnum))/generic_handle_irq(irqnum)/' "$out/mod/irq_sim.c"
  grep -q 'generic_handle_irq(irqnum)' "$out/mod/irq_sim.c" || { log "irq_sim.c patch did not apply"; return 1; }
  printf 'obj-m := gpio-sim-oot.o\ngpio-sim-oot-y := gpio-sim.o irq_sim.o\n' >"$out/mod/Makefile"
  if [ "$arch" = amd64 ]; then make -s -C "$hdr" M="$out/mod" modules >"$out/build.log" 2>&1; else
    make -s -C "$hdr" M="$out/mod" ARCH=arm64 CROSS_COMPILE=aarch64-linux-gnu- DEB_BUILD_ARCH=amd64 \
      DEB_HOST_ARCH=arm64 DEB_HOST_GNU_TYPE=aarch64-linux-gnu modules >"$out/build.log" 2>&1; fi
  cp "$out/mod/gpio-sim-oot.ko" "$CACHE/gpio-sim-oot-$arch.ko"
  rm -rf "$out/root"
}
log "extracting gpio-sim.c, gpiolib.h, irq_sim.c from linux-source-$KMAJ"
mkdir -p "$CACHE/src"
src_deb=$(compgen -G "$CACHE/debs/linux-source-${KMAJ}_*_all.deb")
dpkg-deb --fsys-tarfile "$src_deb" | tar -xO "./usr/src/linux-source-$KMAJ.tar.xz" \
  | tar -xJ -C "$CACHE/src" --strip-components=1 "linux-source-$KMAJ/drivers/gpio/gpio-sim.c" \
      "linux-source-$KMAJ/drivers/gpio/gpiolib.h" "linux-source-$KMAJ/kernel/irq/irq_sim.c"
GSIM_AMD64=; GSIM_ARM64=
build_gpio_sim amd64 && GSIM_AMD64=$CACHE/gpio-sim-oot-amd64.ko || log "gpio-sim amd64 build failed: $CACHE/gsim-amd64/build.log"
if [ $HAVE_ARM = 1 ] && command -v aarch64-linux-gnu-gcc >/dev/null; then
  build_gpio_sim arm64 && GSIM_ARM64=$CACHE/gpio-sim-oot-arm64.ko || log "gpio-sim arm64 build failed: $CACHE/gsim-arm64/build.log"
fi

cat >"$CACHE/env.sh" <<ENV
# written by tests/hil/prepare.sh
HIL_KV=$KV
HIL_KDIR_AMD64=$CACHE/k-amd64
HIL_KERNEL_AMD64=$CACHE/k-amd64/boot/vmlinuz-$KV-amd64
HIL_HAVE_ARM64=$HAVE_ARM
HIL_KDIR_ARM64=$CACHE/k-arm64
HIL_KERNEL_ARM64=$CACHE/k-arm64/boot/vmlinuz-$KV-arm64
HIL_BUSYBOX_ARM64=$CACHE/bb-arm64/bin/busybox
HIL_GPIOD_ARM64=$CACHE/bb-arm64/usr/bin
HIL_GSIM_AMD64=$GSIM_AMD64
HIL_GSIM_ARM64=$GSIM_ARM64
ENV
touch "$CACHE/.done"
log "cache ready: $CACHE"
