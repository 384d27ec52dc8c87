#!/usr/bin/env bash
# Installs every Debian package mirrortrack needs to build, test and run.
# Idempotent: packages already present are skipped, apt-get runs only when
# something is missing. The README's quick start and .ci/run both call this,
# so it is the single list of what the project depends on.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # engine
  libopencv-dev libeigen3-dev libceres-dev nlohmann-json3-dev libcli11-dev
  # live depth cameras (optional at build time; the build uses it when present)
  libopenni2-dev
  # outputs: OSC / TUIO
  liblo-dev liblo-tools
  # GUI and offscreen rendering
  libimgui-dev libglfw3-dev libgl-dev libosmesa6-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # running the real window headless and taking screenshots of it
  xvfb xauth imagemagick
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
