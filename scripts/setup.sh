#!/usr/bin/env bash
# Installs the Debian packages orslam needs (only those missing; quiet otherwise)
# and builds it in Release into build/. Idempotent: a second run only rebuilds
# what changed. Usage: scripts/setup.sh [--baselines]
#   --baselines: also Open3D and PCL, which bench/bench_recon then runs beside orslam's
#   kernels as the baselines (benchmark only; never linked into orslam itself).
set -euo pipefail
cd "$(dirname "$0")/.."

baselines=false
for arg in "$@"; do
  case "$arg" in
    --baselines) baselines=true ;;
    *) echo "setup: unknown argument '$arg' (usage: scripts/setup.sh [--baselines])" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libopencv-dev libceres-dev libtbb-dev libpng-dev zlib1g-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
)
$baselines && packages+=(libopen3d-dev libpcl-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi

# Configured once; again with --baselines, so that bench_recon finds the packages just installed.
if [ ! -f build/build.ninja ] || $baselines; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build build --parallel "$(nproc)"
echo "setup: build/orslam is ready"
