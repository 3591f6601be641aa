#!/usr/bin/env bash
# Installs the rootful podman/buildah tool chain deploy/test-image.sh needs, from Debian 12's
# archive. Kept out of deploy/install-deps.sh so ordinary builds and CI stay lean.
# Idempotent: skips apt when every package is already present.
set -euo pipefail

packages=(
  podman buildah runc uidmap slirp4netns fuse-overlayfs containernetworking-plugins debootstrap
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-container-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-container-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
