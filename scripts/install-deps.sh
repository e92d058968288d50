#!/bin/sh
# Installs the Debian 12 packages probecal needs, and nothing when they are all present.
# Run as root on a fresh machine (or with sudo). Only Debian packages; nothing is downloaded
# at build time.
set -eu

PACKAGES="
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev libqt6sql6-sqlite libeigen3-dev libceres-dev libqcustomplot-dev
  libserialport-dev libsqlite3-dev nlohmann-json3-dev libfftw3-dev libnetcdf-dev libmatio-dev
  libnlopt-cxx-dev libgtest-dev libgmock-dev libbenchmark-dev xvfb clang
  clang-19 libclang-rt-19-dev netcdf-bin
  fonts-dejavu-core python3-minimal util-linux
"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -z "$missing" ]; then
  echo "install-deps: all packages present" >&2
  exit 0
fi

echo "install-deps: installing:$missing" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
# shellcheck disable=SC2086
$SUDO apt-get install -y --no-install-recommends $missing
