#!/usr/bin/env bash
# The wheel's clean root (scripts/test-wheel.sh): a minimal Debian 12 made with debootstrap, cached in
# ${BESTPICK_CACHE_DIR:-~/.cache/bestpick}/debian12-root. The stamp, written last, records how it was made: a root
# cut short has none and is made anew. A no-op when it is there; .ci/run makes it in the background while the
# sanitized build compiles (it waits mostly on the network). Needs root.
set -euo pipefail
cd "$(dirname "$0")/.."

die() {
  echo "clean-root: error: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap); run it as root or with sudo"
bash scripts/install-deps.sh root
start=$SECONDS
cache=${BESTPICK_CACHE_DIR:-$HOME/.cache/bestpick}
root=$cache/debian12-root
recipe="debootstrap --variant=minbase --include=python3,python3-venv bookworm"
if [ "$(cat "$root/.bestpick-root" 2>/dev/null)" != "$recipe" ]; then
  echo "clean-root: making the clean root $root ($recipe)"
  rm -rf --one-file-system "$root" "$root.tmp"
  mkdir -p "$cache"
  # shellcheck disable=SC2086
  $recipe "$root.tmp" > "$cache/debootstrap.log" 2>&1 \
    || { tail -20 "$cache/debootstrap.log" >&2; rm -rf --one-file-system "$root.tmp"; die "debootstrap failed (log: $cache/debootstrap.log)"; }
  rm -f "$root.tmp"/var/cache/apt/archives/*.deb
  echo "$recipe" > "$root.tmp/.bestpick-root"
  mv "$root.tmp" "$root"
  echo "clean-root: root made in $((SECONDS - start)) s"
else
  echo "clean-root: clean root $root (cached)"
fi
