#!/usr/bin/env bash
# Prepare everything the vcan guest needs, under build/vcan-vm/ of the repository:
#   - the Debian packages qemu-system-x86, busybox-static, cpio, can-utils (apt-get install),
#   - a Debian kernel package (apt-get download + dpkg-deb -x),
#   - the uncompressed vmlinux ELF extracted from its vmlinuz (boots about twice as fast),
#   - the initramfs: busybox-static, /init (init.sh beside this file) and the CAN/9p/overlay modules.
#
# Idempotent: a stamp file (build/vcan-vm/setup.stamp) holds a hash of the inputs (this script,
# init.sh, extract-vmlinux.py, the kernel package name); when it matches and the outputs exist,
# the script exits at once without a word. All messages go to stderr, so that run.sh, used as a
# cargo runner, keeps the test program's stdout clean.
#
# Usage: scripts/vcan-vm/setup.sh [--force]
# Environment: VCANVM_KERNEL_PKG   kernel package to use (default linux-image-6.1.0-58-amd64)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="$repo/build/vcan-vm"
stamp="$build/setup.stamp"

# The kernel package named in docs/vcan-harness.md and the shared notes. When the package lists
# no longer have it (Debian drops old ABI versions), the one linux-image-amd64 depends on is used.
wanted_kernel="${VCANVM_KERNEL_PKG:-linux-image-6.1.0-58-amd64}"
apt_packages=(qemu-system-x86 busybox-static cpio can-utils)
# Programs that must exist afterwards (checked on the quick path too: a fresh machine may have the
# build/ folder restored but not the packages).
need_programs=(qemu-system-x86_64 busybox cpio candump cansend dpkg-deb python3)

# Module load order that works (shared notes): each module comes after the ones it depends on.
# The order is checked below against each .ko's own "depends=" field.
modules=(virtio_ring virtio_pci_modern_dev virtio_pci_legacy_dev virtio virtio_pci
         9pnet 9pnet_virtio netfs fscache 9p overlay
         can can-raw can-bcm can-gw can-isotp can-dev vcan)

log() { echo "vcan-vm setup: $*" >&2; }
die() { echo "vcan-vm setup: ERROR: $*" >&2; exit 1; }

force=0
case "${1:-}" in
    "") ;;
    --force) force=1 ;;
    *) die "unknown argument '$1' (usage: setup.sh [--force])" ;;
esac

# Hash of everything the outputs are made from. The chosen kernel package is added once known.
inputs_hash() {
    cat "$here/setup.sh" "$here/init.sh" "$here/extract-vmlinux.py" | sha256sum | cut -d' ' -f1
}

# --- quick path -------------------------------------------------------------------------------
# The stamp's lines: the hash, the kernel package used, the kernel package asked for.
quick_ok() {
    [[ -f "$stamp" && -f "$build/initramfs.cpio" && -f "$build/boot-kernel" ]] || return 1
    [[ "$(head -n1 "$stamp")" == "$(inputs_hash)" ]] || return 1
    [[ -f "$(cat "$build/boot-kernel")" ]] || return 1
    # The kernel asked for must be the one the stamp was made for.
    [[ "$(sed -n 3p "$stamp")" == "$wanted_kernel" ]] || return 1
    local p
    for p in "${need_programs[@]}"; do command -v "$p" >/dev/null 2>&1 || return 1; done
}
if [[ $force == 0 ]] && quick_ok; then
    exit 0
fi

mkdir -p "$build"
# Two run.sh started at once on a fresh machine would both get here: let one do the work and the
# other wait for it, then find everything done.
exec 9>"$build/setup.lock"
flock 9
if [[ $force == 0 ]] && quick_ok; then
    exit 0
fi

# --- 1. apt packages --------------------------------------------------------------------------
apt_updated=0
apt_update_once() {
    if [[ $apt_updated == 0 ]]; then
        log "apt-get update"
        DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2 || die "apt-get update failed"
        apt_updated=1
    fi
}

missing=()
for p in "${apt_packages[@]}"; do
    if [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" != "install ok installed" ]]; then
        missing+=("$p")
    fi
done
if ((${#missing[@]})); then
    apt_update_once
    log "apt-get install ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2 \
        || die "apt-get install ${missing[*]} failed"
fi
for p in "${need_programs[@]}"; do
    command -v "$p" >/dev/null 2>&1 || die "'$p' not found after installing ${apt_packages[*]}"
done
# busybox-static installs /bin/busybox; it must really be static, since the initramfs has no libc.
busybox_bin="$(command -v busybox)"
if ldd "$busybox_bin" >/dev/null 2>&1; then
    die "$busybox_bin is dynamically linked (is the 'busybox' package installed instead of 'busybox-static'?)"
fi

# --- 2. kernel package ------------------------------------------------------------------------
# An already downloaded .deb of the wanted package is used as it is (no apt look-up at all).
debs="$build/debs"
mkdir -p "$debs"
find_deb() { compgen -G "$debs/${1}_*_amd64.deb" | head -n1 || true; }

kernel_pkg="$wanted_kernel"
deb="$(find_deb "$kernel_pkg")"
if [[ -z "$deb" ]]; then
    # A previous run may have settled on the fallback package: use its .deb if it is there.
    if [[ -f "$build/kernel-pkg" ]] && [[ -n "$(find_deb "$(cat "$build/kernel-pkg")")" ]]; then
        kernel_pkg="$(cat "$build/kernel-pkg")"
        deb="$(find_deb "$kernel_pkg")"
        if [[ "$kernel_pkg" != "$wanted_kernel" ]]; then
            log "NOTICE: using the already downloaded $kernel_pkg instead of $wanted_kernel (not in the package lists)"
        fi
    fi
fi
if [[ -z "$deb" ]]; then
    # Is the wanted version in the package lists? If not, refresh them once and ask again.
    known() { apt-cache show "$1" >/dev/null 2>&1; }
    if ! known "$kernel_pkg"; then
        apt_update_once
    fi
    if ! known "$kernel_pkg"; then
        fallback="$(apt-cache depends linux-image-amd64 2>/dev/null \
                    | sed -n 's/^ *Depends: \(linux-image-[^ ]*\).*/\1/p' | head -n1)"
        [[ -n "$fallback" ]] || die "$kernel_pkg is not available and 'apt-cache depends linux-image-amd64' names no kernel"
        log "NOTICE: $kernel_pkg is not available from apt; using $fallback (named by 'apt-cache depends linux-image-amd64')"
        kernel_pkg="$fallback"
    fi
    log "apt-get download $kernel_pkg"
    # The sandbox user _apt may not write into the build folder: download as root, without a warning.
    (cd "$debs" && apt-get download -qq -o APT::Sandbox::User=root "$kernel_pkg" >&2) || die "apt-get download $kernel_pkg failed"
    deb="$(find_deb "$kernel_pkg")"
    [[ -n "$deb" ]] || die "apt-get download $kernel_pkg left no .deb in $debs"
fi
echo "$kernel_pkg" > "$build/kernel-pkg"

# --- 3. unpack --------------------------------------------------------------------------------
# Unpacked into a temporary folder and renamed, so that an interrupted unpack is never mistaken
# for a complete one. The folder is named after the .deb, so a new kernel gets a new folder.
kroot="$build/kernel/$(basename "$deb" .deb)"
if [[ ! -f "$kroot/.unpacked" ]]; then
    log "unpacking $(basename "$deb")"
    rm -rf "$kroot" "$kroot.tmp"
    mkdir -p "$kroot.tmp"
    dpkg-deb -x "$deb" "$kroot.tmp" || die "dpkg-deb -x $deb failed"
    touch "$kroot.tmp/.unpacked"
    mv "$kroot.tmp" "$kroot"
fi
vmlinuz="$(compgen -G "$kroot/boot/vmlinuz-*" | head -n1 || true)"
[[ -n "$vmlinuz" ]] || die "no boot/vmlinuz-* in $deb"
kver="${vmlinuz##*/vmlinuz-}"
moddir="$kroot/lib/modules/$kver"
[[ -d "$moddir/kernel" ]] || die "no lib/modules/$kver/kernel in $deb"

# --- 4. uncompressed vmlinux ------------------------------------------------------------------
vmlinux="$build/vmlinux-$kver"
if [[ ! -f "$vmlinux" ]]; then
    log "extracting the uncompressed vmlinux from $(basename "$vmlinuz")"
    if python3 "$here/extract-vmlinux.py" "$vmlinuz" "$vmlinux"; then
        :
    else
        rm -f "$vmlinux"
        log "##################################################################################"
        log "NOTICE: could not extract the uncompressed vmlinux; FALLING BACK to booting the"
        log "        compressed $vmlinuz (works, but each boot takes about twice as long)"
        log "##################################################################################"
    fi
fi
if [[ -f "$vmlinux" ]]; then
    echo "$vmlinux" > "$build/boot-kernel"
else
    echo "$vmlinuz" > "$build/boot-kernel"
fi

# --- 5. initramfs -----------------------------------------------------------------------------
# Layout: /init (init.sh), /bin/busybox (the applet links are made by /init at boot),
# /lib/modules/NAME.ko for each module, /modules.order (the names, in load order).
stage="$build/initramfs.tmp"
rm -rf "$stage"
mkdir -p "$stage"/{bin,dev,proc,sys,mnt,lib/modules}
cp "$busybox_bin" "$stage/bin/busybox"
cp "$here/init.sh" "$stage/init"
chmod 755 "$stage/init" "$stage/bin/busybox"

# Module names use '-' and '_' interchangeably; the .ko file may be either (can-raw.ko, 9pnet_virtio.ko).
find_module() {
    local alt="${1//-/_}" alt2="${1//_/-}"
    find "$moddir/kernel" \( -name "$1.ko*" -o -name "$alt.ko*" -o -name "$alt2.ko*" \) | head -n1
}
# The "depends=" field of a module's .modinfo section (a comma-separated list, possibly empty).
module_depends() {
    tr '\0' '\n' < "$1" | sed -n 's/^depends=//p' | head -n1
}
declare -A loaded=()
: > "$stage/modules.order"
for m in "${modules[@]}"; do
    ko="$(find_module "$m")"
    [[ -n "$ko" ]] || die "module $m not found under $moddir/kernel (built into this kernel, or renamed?)"
    canon="${m//-/_}"
    out="$stage/lib/modules/$canon.ko"
    # busybox insmod cannot read compressed modules: decompress them here.
    case "$ko" in
        *.ko) cp "$ko" "$out" ;;
        *.ko.xz) xz -dc "$ko" > "$out" ;;
        *.ko.zst) zstd -dcq "$ko" > "$out" ;;
        *.ko.gz) gzip -dc "$ko" > "$out" ;;
        *) die "module $ko has an unknown compression" ;;
    esac
    # Every dependency must already be in the list: insmod does not resolve dependencies.
    deps="$(module_depends "$out")"
    IFS=',' read -r -a deplist <<< "$deps"
    for d in "${deplist[@]}"; do
        [[ -n "$d" ]] || continue
        [[ -n "${loaded[${d//-/_}]:-}" ]] || die "module $m depends on $d, which is not loaded before it"
    done
    loaded[$canon]=1
    echo "$canon" >> "$stage/modules.order"
done

# A newc cpio archive, uncompressed: it is a few MB, and the kernel unpacks it faster than it
# would inflate a compressed one under emulation. Sorted for a reproducible archive.
(cd "$stage" && find . -mindepth 1 -print0 | LC_ALL=C sort -z \
    | cpio --null -o -H newc --quiet --owner=0:0 > "$build/initramfs.cpio.tmp") \
    || die "cpio failed"
mv "$build/initramfs.cpio.tmp" "$build/initramfs.cpio"
rm -rf "$stage"

printf '%s\n%s\n%s\n' "$(inputs_hash)" "$kernel_pkg" "$wanted_kernel" > "$stamp"
log "ready: kernel $kver ($(basename "$(cat "$build/boot-kernel")")), $(du -h "$build/initramfs.cpio" | cut -f1) initramfs, modules: ${modules[*]}"
