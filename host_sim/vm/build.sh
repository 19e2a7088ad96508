#!/usr/bin/env bash
# Prepares build/vm/ for host_sim/vcan-run: a Debian kernel (which has CAN as
# modules), the modules vcan-run needs, and a busybox initramfs whose /init is
# host_sim/vm/init. Usage: host_sim/vm/build.sh [OUTDIR]   (default build/vm)
# Idempotent: the kernel is downloaded once; the initramfs is rebuilt when
# this script or the init script is newer. Installs its Debian packages via
# tools/deps/apt.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../.." && pwd)
out=${1:-$top/build/vm}
mkdir -p "$out"
out=$(cd "$out" && pwd)
say() { echo "vm-build: $*" >&2; }

# One builder at a time (parallel make, several vcan-run at once).
exec 9>"$out/.lock"
flock 9

"$top/tools/deps/apt.sh" qemu-system-x86 busybox-static cpio xz-utils

# Modules wanted in the guest; their dependencies are found from each .ko's
# own .modinfo "depends=" list and loaded first.
WANT=(can can-raw can-dev vcan virtio_ring virtio virtio_pci_modern_dev
      virtio_pci_legacy_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p
      virtio-rng)

# Finds the compressed payload in a bzImage by its magic and unpacks it
# until it is an ELF file (like the kernel's scripts/extract-vmlinux).
extract_vmlinux() {
  local img=$1 dst=$2 magic tool off
  for magic in 'fd377a585a00:xz -dc' '1f8b0800:gzip -dc' '28b52ffd:zstd -qdc' '5d000000:xz -dc --format=lzma'; do
    tool=${magic#*:}; magic=${magic%%:*}
    command -v "${tool%% *}" >/dev/null || continue
    for off in $(od -An -v -tx1 -w1 "$img" | tr -d ' \n' | grep -ob "$magic" | cut -d: -f1); do
      [ $((off % 2)) -eq 0 ] || continue
      tail -c +$((off / 2 + 1)) "$img" | $tool > "$dst" 2>/dev/null
      if [ "$(head -c 4 "$dst" | od -An -tx1 | tr -d ' ')" = 7f454c46 ]; then return 0; fi
    done
  done
  return 1
}

if [ ! -s "$out/vmlinuz" ] || [ ! -s "$out/modules.order" ]; then
  meta=linux-image-amd64
  pkg=$(apt-cache depends "$meta" 2>/dev/null | sed -n 's/^ *Depends: *\(linux-image-[0-9][^ ]*\).*/\1/p' | head -1 || true)
  if [ -z "$pkg" ]; then
    say "apt-get update (no package list for $meta yet)"
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
    $SUDO apt-get update -qq
    pkg=$(apt-cache depends "$meta" | sed -n 's/^ *Depends: *\(linux-image-[0-9][^ ]*\).*/\1/p' | head -1)
  fi
  [ -n "$pkg" ] || { say "cannot find the versioned package behind $meta"; exit 1; }
  say "downloading $pkg (Debian kernel with CAN modules)"
  dl=$(mktemp -d "$out/dl.XXXXXX")
  trap 'rm -rf "$dl"' EXIT
  (cd "$dl" && apt-get download -q -o APT::Sandbox::User=root "$pkg" >/dev/null)
  deb=$(ls "$dl"/*.deb)
  say "unpacking $(basename "$deb")"
  dpkg-deb -x "$deb" "$dl/root"
  kver=$(ls "$dl/root/lib/modules" | head -1)
  rm -rf "$out/modules" && mkdir -p "$out/modules"
  # name -> file (module names treat '-' and '_' alike)
  declare -A file_of=()
  while IFS= read -r f; do
    b=$(basename "$f"); b=${b%%.ko*}; file_of[${b//-/_}]=$f
  done < <(find "$dl/root/lib/modules/$kver/kernel" -name '*.ko*')
  declare -A done_=()
  order=()
  load() {   # depth-first: dependencies first
    local n=${1//-/_} f tmp deps d
    [ -n "${done_[$n]:-}" ] && return 0
    done_[$n]=1
    f=${file_of[$n]:-}
    if [ -z "$f" ]; then
      say "module $1: no .ko in $kver (built in or absent), skipped"
      return 0
    fi
    tmp="$out/modules/$n.ko"
    case "$f" in
      *.ko.xz)  xz -dc "$f" > "$tmp" ;;
      *.ko.zst) "$top/tools/deps/apt.sh" zstd; zstd -qdc "$f" > "$tmp" ;;
      *.ko.gz)  gzip -dc "$f" > "$tmp" ;;
      *)        cp "$f" "$tmp" ;;
    esac
    deps=$(tr '\0' '\n' < "$tmp" | sed -n 's/^depends=//p' | head -1 | tr ',' ' ')
    for d in $deps; do load "$d"; done
    order+=("$n")
  }
  for m in "${WANT[@]}"; do load "$m"; done
  cp "$dl/root/boot/vmlinuz-$kver" "$out/vmlinuz"
  cp "$dl/root/boot/config-$kver" "$out/config"
  rm -f "$out/vmlinux" "$out/vmlinux.none"
  printf '%s\n' "${order[@]}" > "$out/modules.order"
  echo "$kver" > "$out/kernel-version"
  rm -rf "$dl"; trap - EXIT
  say "kernel $kver, modules: ${order[*]}"
fi

# The uncompressed ELF vmlinux boots through its PVH entry point: QEMU loads
# it directly, which skips the bzImage's in-guest decompression (about 3 s
# under TCG). Needs CONFIG_PVH; without it vcan-run boots vmlinuz.
if [ ! -s "$out/vmlinux" ] && [ ! -e "$out/vmlinux.none" ]; then
  if grep -q '^CONFIG_PVH=y' "$out/config" 2>/dev/null && extract_vmlinux "$out/vmlinuz" "$out/vmlinux.tmp"; then
    mv "$out/vmlinux.tmp" "$out/vmlinux"; say "extracted vmlinux (PVH boot)"
  else
    rm -f "$out/vmlinux.tmp"; touch "$out/vmlinux.none"; say "no PVH vmlinux; booting the bzImage"
  fi
fi

if [ ! -s "$out/initramfs.cpio" ] || [ "$here/init" -nt "$out/initramfs.cpio" ] \
   || [ "$here/build.sh" -nt "$out/initramfs.cpio" ] || [ "$out/modules.order" -nt "$out/initramfs.cpio" ]; then
  say "building initramfs"
  ir=$(mktemp -d "$out/ir.XXXXXX")
  trap 'rm -rf "$ir"' EXIT
  mkdir -p "$ir"/{bin,dev,proc,sys,newroot,ctl,lib/modules}
  cp /bin/busybox "$ir/bin/busybox"
  cp "$here/init" "$ir/init"; chmod 755 "$ir/init"
  cp "$out"/modules/*.ko "$ir/lib/modules/"
  cp "$out/modules.order" "$ir/lib/modules/order"
  (cd "$ir" && find . -print0 | cpio --null -o -H newc --quiet -R 0:0) > "$out/initramfs.cpio.tmp"
  mv "$out/initramfs.cpio.tmp" "$out/initramfs.cpio"
  rm -rf "$ir"; trap - EXIT
  say "ready: $out (kernel $(cat "$out/kernel-version"))"
fi
