#!/usr/bin/env bash
# Builds the arm64 (Debian 12) sysroot that toolchains/aarch64-linux-gnu.cmake compiles
# and links against, by extracting Debian's arm64 packages with mmdebstrap. Nothing is
# executed inside it (variant "extract"), so no qemu binfmt set-up or chroot is needed.
#
#   toolchains/make-arm64-sysroot.sh [DIR]     default DIR: build/sysroot-arm64
#
# Idempotent: a sysroot whose package list matches this script is kept as it is.
# Packages come from the host's own apt sources, so it works wherever apt-get does.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
case "${1:-}" in -h|--help) sed -n '2,9p' "$0"; exit 0 ;; esac
dir=${1:-$here/../build/sysroot-arm64}
mkdir -p "$(dirname "$dir")"
dir="$(cd "$(dirname "$dir")" && pwd)/$(basename "$dir")"

packages=(
  libc6-dev libstdc++-12-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libeigen3-dev libgtest-dev libgmock-dev
  libsuitesparse-dev
  cyclonedds-dev cyclonedds-tools
)
stamp_text="${packages[*]}"
stamp="$dir/.wayword-sysroot"

if [[ -f "$stamp" && "$(cat "$stamp")" == "$stamp_text" ]]; then
  echo "make-arm64-sysroot: $dir is up to date"
  exit 0
fi

command -v mmdebstrap >/dev/null || { echo "make-arm64-sysroot: mmdebstrap missing (toolchains/install-deps.sh --cross)" >&2; exit 1; }

sources=()
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
  [[ -s "$f" ]] && sources+=("$f")
done
[[ ${#sources[@]} -gt 0 ]] || { echo "make-arm64-sysroot: no apt sources found in /etc/apt" >&2; exit 1; }

echo "make-arm64-sysroot: extracting ${#packages[@]} packages and their dependencies into $dir"
rm -rf "$dir.tmp"
mmdebstrap --quiet --variant=extract --architectures=arm64 \
  --include="$(IFS=,; echo "${packages[*]}")" bookworm "$dir.tmp" "${sources[@]}"

# "extract" runs no maintainer scripts, so update-alternatives never made the
# libblas.so.3 / liblapack.so.3 links that OpenCV's core library needs at link time.
lib="$dir.tmp/usr/lib/aarch64-linux-gnu"
[[ -e "$lib/blas/libblas.so.3" ]] && ln -sf blas/libblas.so.3 "$lib/libblas.so.3"
[[ -e "$lib/lapack/liblapack.so.3" ]] && ln -sf lapack/liblapack.so.3 "$lib/liblapack.so.3"

echo "$stamp_text" > "$dir.tmp/.wayword-sysroot"
rm -rf "$dir"
mv "$dir.tmp" "$dir"
echo "make-arm64-sysroot: done ($(du -sh "$dir" | cut -f1))"
