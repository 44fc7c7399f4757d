#!/usr/bin/env bash
# Installs the Debian 12 packages Morpho builds, tests and renders with. Idempotent: it only
# calls apt-get when a package is missing. Runs as root, or through sudo.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  blender
  libembree-dev libtbb-dev pybind11-dev
  libopenimageio-dev openimageio-tools
  python3-dev python3-numpy python3-pytest python3-matplotlib
  libgtest-dev libbenchmark-dev
  hyperfine
  xvfb xauth libgl1-mesa-dri
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "Installing missing Debian packages: ${missing[*]}"
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
