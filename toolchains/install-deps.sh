#!/usr/bin/env bash
# Installs everything Wayword needs to build and test on Debian 12 (bookworm), from
# Debian's archive only. Idempotent: packages already present are not touched, and
# when nothing is missing the script does nothing but say so.
#
#   toolchains/install-deps.sh           host build + tests
#   toolchains/install-deps.sh --cross   also the aarch64 cross toolchain and qemu
#
# Must run as root (or with sudo available) on a fresh machine.
set -euo pipefail

want_cross=0
for arg in "$@"; do
  case "$arg" in
    --cross) want_cross=1 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown argument '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

host_packages=(
  build-essential cmake ninja-build pkg-config git ccache python3
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev
  cyclonedds-dev cyclonedds-tools
  libcamera-dev libv4l-dev
  libtesseract-dev tesseract-ocr-eng
  libgtest-dev libgmock-dev libbenchmark-dev
  libceres-dev libsuitesparse-dev
  fonts-dejavu-core fonts-liberation2
)
cross_packages=(
  crossbuild-essential-arm64 qemu-user mmdebstrap
)

packages=("${host_packages[@]}")
if [[ $want_cross -eq 1 ]]; then packages+=("${cross_packages[@]}"); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
