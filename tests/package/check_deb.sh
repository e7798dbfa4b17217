#!/usr/bin/env bash
# Checks a board package: name, architecture, dependencies, the conffile, every installed file, the unit's key
# lines, the binary's ELF machine and that each shared library it needs is covered by Depends. With HOST_FW, the
# packaged default config is also validated (its paths pointed into the extracted tree) by `arreg-fw --check-config`.
# usage: check_deb.sh DEB ARCH [HOST_FW]      (ARCH: arm64 | armhf | amd64)
set -euo pipefail
deb=$1 arch=$2 hostfw=${3:-}
fail() { echo "check_deb: $deb: $*" >&2; exit 1; }
[ -f "$deb" ] || fail "no such package"
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = arreg-fw ] || fail "Package is '$(field Package)'"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture is '$(field Architecture)', want $arch"
depends=$(field Depends)
# The package names in Depends, versions stripped.
mapfile -t depnames < <(tr ',' '\n' <<<"$depends" | sed -E 's/^ *([^ (]+).*/\1/')
has_dep() { local d; for d in "${depnames[@]}"; do [ "$d" = "$1" ] && return 0; done; return 1; }
for d in libc6 libstdc++6 libgpiod2; do
  has_dep "$d" || fail "Depends ($depends) lacks $d"
done
dpkg-deb --info "$deb" conffiles | grep -qx /etc/arreg/arreg-fw.json || fail "the config is not a conffile"
contents=$(dpkg-deb -c "$deb" | awk '{print $NF}')
for f in ./usr/bin/arreg-fw ./lib/systemd/system/arreg-fw.service ./etc/arreg/arreg-fw.json \
         ./usr/share/arreg/camera.json ./usr/share/arreg/target.json; do
  grep -qx -- "$f" <<<"$contents" || fail "missing $f"
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
dpkg-deb -x "$deb" "$tmp"
unit=$tmp/lib/systemd/system/arreg-fw.service
for line in "Type=simple" "ExecStart=/usr/bin/arreg-fw --config /etc/arreg/arreg-fw.json" "Restart=on-failure" \
            "RestartPreventExitStatus=2" "WantedBy=multi-user.target"; do
  grep -qx "$line" "$unit" || fail "unit lacks '$line'"
done
# ELF header: EI_CLASS at byte 4 (1 = 32-bit, 2 = 64-bit), e_machine at bytes 18-19 (little endian).
bin=$tmp/usr/bin/arreg-fw
read -r class machine < <(python3 -c 'import sys; b=open(sys.argv[1],"rb").read(20); assert b[:4]==b"\x7fELF"; print(b[4], b[18]|b[19]<<8)' "$bin")
case $arch in
  arm64) want="2 183" ;;  # ELFCLASS64, EM_AARCH64
  armhf) want="1 40" ;;   # ELFCLASS32, EM_ARM
  amd64) want="2 62" ;;   # ELFCLASS64, EM_X86_64
esac
[ "$class $machine" = "$want" ] || fail "binary is ELF class/machine '$class $machine', want '$want'"
needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
for lib in $needed; do
  case $lib in
    libc.so.6|libm.so.6|ld-linux*) pkg=libc6 ;;
    libstdc++.so.6) pkg=libstdc++6 ;;
    libgcc_s.so.1) pkg=libgcc-s1 ;;
    libgpiod.so.2) pkg=libgpiod2 ;;
    *) fail "binary needs $lib, which no Depends entry provides" ;;
  esac
  has_dep "$pkg" || fail "binary needs $lib but Depends lacks $pkg"
done
if [ -n "$hostfw" ] && [ ! -x "$hostfw" ]; then
  echo "check_deb: note: $hostfw not built, packaged config not validated" >&2
elif [ -n "$hostfw" ]; then
  sed "s#/usr/share/arreg/#$tmp/usr/share/arreg/#g" "$tmp/etc/arreg/arreg-fw.json" > "$tmp/check.json"
  "$hostfw" --config "$tmp/check.json" --check-config || fail "the packaged config does not pass --check-config"
fi
echo "check_deb: $deb: ok ($arch; needs: $(echo $needed))"
