#!/usr/bin/env bash
# Installs every build and test dependency of lipcart from Debian 12's archive.
# Idempotent: skips apt when every package is already present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler prometheus-cpp-dev
  clang-format openssl
  clang-14 libclang-rt-14-dev
  nginx python3-yaml
  # TTS front ends, video and the browser viewer's test (docs/say.md, docs/viewer.md).
  # Node.js and npm come with the machine (platform notes); Debian's npm conflicts with it.
  espeak-ng libespeak-ng-dev festival festvox-kallpc16k ffmpeg chromium python3-numpy
)

# The browser viewer's three.js and esbuild from npm (client/web/package-lock.json), then its
# bundle client/web/dist/viewer.js (docs/viewer.md). npm ci runs only when the lock file changed
# since the last install, so this is offline and a no-op on a current tree.
web=$(cd "$(dirname "$0")/.." && pwd)/client/web
if command -v npm >/dev/null; then
  lock_sum=$(sha256sum "$web/package-lock.json" | cut -d' ' -f1)
  if [ "$(cat "$web/node_modules/.lipcart-lock-sha256" 2>/dev/null)" != "$lock_sum" ]; then
    npm ci --prefix "$web" --no-audit --no-fund --loglevel=error
    echo "$lock_sum" >"$web/node_modules/.lipcart-lock-sha256"
  fi
  npm run --prefix "$web" --silent build >/dev/null
else
  echo "install-deps: npm not found; the viewer (client/web) and its test need Node.js 20 and npm" >&2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
