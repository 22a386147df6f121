#!/usr/bin/env bash
# Installs the Debian packages this project needs (only those missing) and builds it.
# Usage: deploy/setup.sh [--no-build] [BUILD_DIR]
# Safe to run again: packages already present are skipped, the build is incremental.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build_dir="$root/build"
do_build=1
for arg in "$@"; do
  case "$arg" in
    --no-build) do_build=0 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) build_dir=$arg ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libsqlite3-dev sqlite3 nlohmann-json3-dev
  cyclonedds-dev cyclonedds-tools libcjson-dev gnuplot-nox
  openssl libssl-dev libtinyxml2-dev libzip-dev zip unzip parallel
  procps iproute2 iptables
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

if [ "$do_build" -eq 1 ]; then
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j "$jobs"
fi
