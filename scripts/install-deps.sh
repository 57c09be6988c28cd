#!/usr/bin/env bash
# Installs the Debian 12 packages ihmbench builds against; skips what is already present.
# Idempotent: a second run installs nothing and exits 0.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config ccache git
  libeigen3-dev libassimp-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  libcgal-dev libgmp-dev libmpfr-dev libtbb-dev
  libbullet-dev libbullet-extras-dev libbox2d-dev
  libompl-dev libboost-filesystem-dev
  libegl-dev libgles-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev libpng-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev ffmpeg
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev clang-format clang-tidy
  chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
