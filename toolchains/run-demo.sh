#!/usr/bin/env bash
# The README's first command: installs what is missing (Debian 12, apt-get), builds
# the default preset into build/, and runs Wayword's main job on its embedded
# default: the simulated office walk (9 traverses of a 20 m x 12 m corridor loop with
# the 25 lexicon signs). The session is rendered once into build/sessions/ and
# reused by later runs; decoder models are learned once on a second simulated walk
# (`wayword train`), then the job runs text-SLAM on the session (`wayword run`) and
# shows where the report and the pictures are.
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
# Decoder models learned on another walk (seed 2), never on the session evaluated.
training=build/sessions/training-seed2
models=build/models/junction-seed2.txt
if [[ -f "$training/.wayword-complete" && "$(cat "$training/.wayword-complete")" == "$fingerprint" && -f $models ]]; then
  echo "+ reusing the decoder models in $models"
else
  rm -rf "$training" && mkdir -p build/models
  echo "+ build/bin/wayword sim --out $training --seed 2 --duration 120     (once)"
  build/bin/wayword sim --out "$training" --seed 2 --duration 120
  echo "+ build/bin/wayword train $training --out $models"
  build/bin/wayword train "$training" --out "$models"
  echo "$fingerprint" > "$training/.wayword-complete"
fi
echo
echo "+ build/bin/wayword run $session --out build/run-default --models $models --config config/trained-models.yaml     (about 2 minutes)"
build/bin/wayword run "$session" --out build/run-default --models "$models" --config config/trained-models.yaml
echo
cat build/run-default/report.txt
echo
echo "pictures: build/run-default/trajectory.svg (from above) and build/run-default/error.svg (error over time)"
