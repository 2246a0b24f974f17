#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
# Installing needs root (or sudo); when every package is there it needs neither. Safe
# to run again: it installs only what is missing.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake pkg-config git
  libpcl-dev libeigen3-dev libflann-dev liblz4-dev libboost-dev
  libgeographiclib-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  librosbag-dev libsensor-msgs-dev
  python3-matplotlib
  clang libclang-rt-14-dev libomp-14-dev  # the sanitizer and fuzzing build (scripts/sanitize.sh)
  pcl-tools  # pcl_viewer, to look at the maps (README)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] && [ "$(id -u)" -ne 0 ]; then
  if command -v sudo > /dev/null; then
    exec sudo -E bash "$0" "$@"
  fi
  echo "[install_deps] missing packages: ${missing[*]}" >&2
  echo "[install_deps] installing them needs root and this machine has no sudo: run as root" >&2
  exit 1
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "[install_deps] installing: ${missing[*]}"
  apt-get update -qq
  # The .deb files are downloaded into a folder of this run's own, deleted once they are
  # installed (1.5 GB on a fresh machine; on a CI machine short of disk they left too
  # little room for the tests' datasets). apt's own cache is left as it was.
  # (APT::Keep-Downloaded-Packages=false does not do it for apt-get: tried, they stayed.)
  debs=$(mktemp -d)
  trap 'rm -rf "$debs"' EXIT # also when the install fails
  chmod 755 "$debs" && mkdir -p "$debs/partial"
  apt-get install -y -qq --no-install-recommends \
    -o Dir::Cache::archives="$debs/" "${missing[@]}"
else
  echo "[install_deps] all packages present"
fi
