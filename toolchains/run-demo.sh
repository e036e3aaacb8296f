#!/usr/bin/env bash
# The README's first command: installs what is missing (Debian 12, apt-get), builds
# the default preset into build/, and runs Wayword's main job on its embedded
# default: the simulated office walk (9 traverses of a 20 m x 12 m corridor loop with
# the 25 lexicon signs). The session is rendered once into build/sessions/ and
# reused by later runs (rendered again only when the simulator changed), and so is a
# shorter walk of another building with the same signs (seed 2: other fonts, sizes and
# plates), from which `wayword train` learns the junction decoder's models (again
# after any rebuild). Then the job runs text-SLAM on the session (`wayword
# run`, decoder models rendered from TrueType faces and learned on the other walk, word
# windows rectified onto their wall from the depth frames) and shows where the report
# and the pictures are.
set -euo pipefail
cd "$(dirname "$0")/.."

toolchains/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"

. toolchains/session-stamps.sh
rendered="$(session_fingerprint build/bin/wayword)"   # a changed simulator renders anew
learned="$(models_fingerprint build/bin/wayword)"     # any rebuilt component learns anew

session=build/sessions/default-seed1
if session_current "$session" "$rendered"; then
  echo "+ reusing the simulated session in $session"
else
  echo "+ build/bin/wayword sim --out $session --seed 1     (about 2 minutes, once)"
  render_session build/bin/wayword "$session" "$rendered" --seed 1
fi

training=build/sessions/training-seed2
models=build/models/junction-seed2.txt
trained="build/models/.junction-seed2-complete"
if session_current "$training" "$rendered"; then
  echo "+ reusing the training walk in $training"
else
  echo "+ build/bin/wayword sim --out $training --seed 2 --duration 120     (about a minute, once)"
  render_session build/bin/wayword "$training" "$rendered" --seed 2 --duration 120
  rm -f "$trained"
fi
if [[ -f "$models" ]] && stamp_matches "$trained" "$learned"; then
  echo "+ reusing the decoder models learned on $training: $models"
else
  mkdir -p build/models
  echo "+ build/bin/wayword train $training --out $models     (about a minute)"
  build/bin/wayword train "$training" --out "$models"
  echo "$learned" > "$trained"
fi
echo
echo "+ build/bin/wayword run $session --out build/run-default --models $models     (about 3 minutes)"
build/bin/wayword run "$session" --out build/run-default --models "$models"
echo
cat build/run-default/report.txt
echo
echo "pictures: build/run-default/trajectory.svg (from above) and build/run-default/error.svg (error over time)"
