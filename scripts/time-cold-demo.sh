#!/usr/bin/env bash
# Times `bash scripts/demo.sh` cold, as a newcomer meets it: in a fresh minimal Debian 12 root (the cached root of
# scripts/clean-root.sh, seen through a throw-away overlay, with the network) that holds only a fresh clone of this
# repository's HEAD: no Debian package of the build, no ccache, no pip cache. Prints every line of the demo's output
# with the seconds since the start, then the total. Needs root (debootstrap, chroot, mounts).
#   bash scripts/time-cold-demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."

die() {
  echo "time-cold-demo: error: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || die "needs root (chroot and mounts); run it as root or with sudo"
bash scripts/clean-root.sh
root=${BESTPICK_CACHE_DIR:-$HOME/.cache/bestpick}/debian12-root
[ -x "$root/usr/bin/python3" ] || die "no clean root in $root"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bestpick-cold-demo.XXXXXX")
[ -n "$tmp" ] && [ -d "$tmp" ] || die "mktemp failed"
cleanup() {
  # The mounts live in the run's own namespace, gone by now; never remove through a mount all the same.
  if grep -q "^$tmp" <<< "$(findmnt -rn -o TARGET)"; then
    echo "time-cold-demo: error: mounts left under $tmp; not removing it" >&2
    return
  fi
  rm -rf --one-file-system "$tmp"
}
trap cleanup EXIT
git clone -q --no-hardlinks . "$tmp/clone"
git -C "$tmp/clone" checkout -q --detach "$(git rev-parse HEAD)"

# What runs in the root: the demo script of the clone, each output line stamped with the seconds since the start.
cat > "$tmp/inside.sh" <<'INSIDE'
set -eu -o pipefail
cd /root/bestpick
start=$(date +%s)
bash scripts/demo.sh 2>&1 | while IFS= read -r line; do printf '%5ds  %s\n' $(( $(date +%s) - start )) "$line"; done
echo "time-cold-demo: bash scripts/demo.sh took $(( $(date +%s) - start )) s on $(nproc) cores"
INSIDE

# A private mount namespace: the overlay, /proc, /dev and /sys exist only inside it and go with it.
cat > "$tmp/namespace.sh" <<'NAMESPACE'
set -eu
root=$1 tmp=$2
[ -d "$root/usr" ] && [ -d "$tmp" ] || { echo "namespace.sh: bad arguments '$root' '$tmp'" >&2; exit 1; }
mkdir -p "$tmp/upper" "$tmp/work" "$tmp/merged"
if ! mount -t overlay overlay -o "lowerdir=$root,upperdir=$tmp/upper,workdir=$tmp/work" "$tmp/merged" 2> /dev/null; then
  cp -a "$root/." "$tmp/merged/"
fi
mount -t proc proc "$tmp/merged/proc"
mount --rbind /dev "$tmp/merged/dev"
mount --rbind /sys "$tmp/merged/sys"
cp /etc/resolv.conf "$tmp/merged/etc/resolv.conf"
# The host's network set-up, which a newcomer's machine has as well: its CA certificates (a proxy's among them) and
# pip's configuration.
cp /etc/ssl/certs/ca-certificates.crt "$tmp/merged/etc/ssl/certs/ca-certificates.crt"
if [ -f /etc/pip.conf ]; then cp /etc/pip.conf "$tmp/merged/etc/pip.conf"; fi
cp -a "$tmp/clone" "$tmp/merged/root/bestpick"
cp "$tmp/inside.sh" "$tmp/merged/root/inside.sh"
exec chroot "$tmp/merged" /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  HOME=/root LANG=C.UTF-8 /bin/bash /root/inside.sh
NAMESPACE

echo "time-cold-demo: bash scripts/demo.sh in a fresh Debian 12 root, on a clone of $(git rev-parse --short HEAD)"
unshare --mount --propagation private sh "$tmp/namespace.sh" "$root" "$tmp"
