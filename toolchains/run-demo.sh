#!/usr/bin/env bash
# The README's first command: installs what is missing (Debian 12, apt-get), builds
# the default preset into build/, and runs Wayword's main job on its embedded
# default: the simulated office walk (9 traverses of a 20 m x 12 m corridor loop with
# the 25 lexicon signs). The session is rendered once into build/sessions/ and
# reused by later runs, and so is a shorter walk of another building with the same
# signs (seed 2: other fonts, sizes and plates), from which `wayword train` learns the
# junction decoder's models once. Then the job runs text-SLAM on the session (`wayword
# run`, decoder models rendered from TrueType faces and learned on the other walk, word
# windows rectified onto their wall from the depth frames) and shows where the report
# and the pictures are.
set -euo pipefail
cd "$(dirname "$0")/.."

toolchains/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"

session=build/sessions/default-seed1
stamp="$session/.wayword-complete"
fingerprint="$(sha256sum build/bin/wayword | cut -c1-16)"   # a rebuilt simulator renders anew
if [[ -f "$stamp" && "$(cat "$stamp")" == "$fingerprint" ]]; then
  echo "+ reusing the simulated session in $session"
else
  rm -rf "$session"
  mkdir -p build/sessions
  echo "+ build/bin/wayword sim --out $session --seed 1     (about 2 minutes, once)"
  build/bin/wayword sim --out "$session" --seed 1
  echo "$fingerprint" > "$stamp"
fi

training=build/sessions/training-seed2
models=build/models/junction-seed2.txt
trained="build/models/.junction-seed2-complete"
if [[ -f "$trained" && -f "$models" && "$(cat "$trained")" == "$fingerprint" ]]; then
  echo "+ reusing the decoder models learned on $training: $models"
else
  rm -rf "$training"
  mkdir -p build/models
  echo "+ build/bin/wayword sim --out $training --seed 2 --duration 120     (about a minute, once)"
  build/bin/wayword sim --out "$training" --seed 2 --duration 120
  echo "+ build/bin/wayword train $training --out $models     (about a minute, once)"
  build/bin/wayword train "$training" --out "$models"
  echo "$fingerprint" > "$trained"
fi
echo
echo "+ build/bin/wayword run $session --out build/run-default --models $models     (about 3 minutes)"
build/bin/wayword run "$session" --out build/run-default --models "$models"
echo
cat build/run-default/report.txt
echo
echo "pictures: build/run-default/trajectory.svg (from above) and build/run-default/error.svg (error over time)"
