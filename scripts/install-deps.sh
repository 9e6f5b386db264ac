#!/usr/bin/env bash
# Installs every Debian package the build and the tests use (idempotent).
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libvtk9-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libgtest-dev
  libgdal-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libhdf5-dev libcairo2-dev fonts-dejavu-core
  chromium-headless-shell   # the report layout test (Reports.FitAnA4LandscapePageAndEveryFigureLoads)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "dependencies installed"
