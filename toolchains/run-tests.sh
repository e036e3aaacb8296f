#!/usr/bin/env bash
# The README's second command: installs what is missing (Debian 12, apt-get; the
# aarch64 cross toolchain, qemu and an arm64 sysroot included), then builds and runs
# the whole test suite in every preset: default, asan (Address + UB sanitizers),
# tsan, and aarch64 (cross build; core, hal and command tests under qemu-aarch64).
#
#   toolchains/run-tests.sh [PRESET...]    default: default asan tsan aarch64
set -euo pipefail
cd "$(dirname "$0")/.."

case "${1:-}" in -h|--help) sed -n '2,7p' "$0"; exit 0 ;; esac
presets=("$@")
[[ ${#presets[@]} -gt 0 ]] || presets=(default asan tsan aarch64)

needs_cross=0
for p in "${presets[@]}"; do [[ $p == aarch64 ]] && needs_cross=1; done
if [[ $needs_cross -eq 1 ]]; then
  toolchains/install-deps.sh --cross
  toolchains/make-arm64-sysroot.sh
else
  toolchains/install-deps.sh
fi

jobs=$(nproc)
summary=()
for preset in "${presets[@]}"; do
  echo "=== preset $preset: configure, build, test"
  start=$SECONDS
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs"
  ctest --preset "$preset" -j"$jobs"
  summary+=("$preset: passed in $((SECONDS - start)) s")
done
echo
echo "=== all presets passed"
printf '  %s\n' "${summary[@]}"
