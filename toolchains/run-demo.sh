#!/usr/bin/env bash
# The README's first command: installs what is missing (Debian 12, apt-get), builds
# the default preset into build/, and runs Wayword's main job on its embedded
# default session. Until the text-SLAM pipeline lands, the main job is
# `wayword inspect` on the small replay shipped in tests/data/tiny_replay.
set -euo pipefail
cd "$(dirname "$0")/.."

toolchains/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"
echo
echo "+ build/bin/wayword inspect tests/data/tiny_replay"
build/bin/wayword inspect tests/data/tiny_replay
