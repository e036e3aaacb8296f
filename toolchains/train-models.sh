#!/usr/bin/env bash
# Learns junction-decoder models from several simulated training walks (seed 2, then
# seeds 7, 8, ...: the 25 lexicon signs in other buildings' fonts, sizes and plates),
# for runs that read more than the main job's one-walk models do. On the main job (in
# the pipeline, with their verifiers) eight walks' models read 0.822 of all words >= 24
# px at precision 0.983 against 0.786 at 0.994 from one, at about 1 ms more a frame; the
# trainer keeps the 128 models a word that stand in best for all it learned (sixteen
# walks', condensed alike: 0.826 at 0.985; docs/RESULTS.md). Rendered walks are reused;
# each new one takes half a minute.
#
#   toolchains/train-models.sh [--walks N] [--out FILE]
#     --walks N   training walks, 1-16 (default 8)
#     --out FILE  the models (default build/models/junction-Nwalks.txt)
#
# Then: build/bin/wayword run SESSION --out DIR --models FILE (or spotter.models).
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
walks=8 out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --walks) walks=${2:?--walks needs a number}; shift 2 ;;
    --out) out=${2:?--out needs a file}; shift 2 ;;
    *) echo "train-models.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
if ! [[ $walks =~ ^[0-9]+$ ]] || (( walks < 1 || walks > 16 )); then
  echo "train-models.sh: --walks must be 1-16, not '$walks'" >&2
  exit 2
fi
[[ -n $out ]] || out="build/models/junction-${walks}walks.txt"
wayword=build/bin/wayword
if [[ ! -x $wayword ]]; then
  echo "train-models.sh: $wayword is not built; run toolchains/run-demo.sh or cmake --build --preset default first" >&2
  exit 1
fi

. toolchains/session-stamps.sh
fingerprint="$(session_fingerprint "$wayword")"   # a changed simulator renders anew
seeds=(2)
for ((s = 7; ${#seeds[@]} < walks; ++s)); do seeds+=("$s"); done
sessions=()
render() {
  local seed=$1 session=$2
  render_session "$wayword" "$session" "$fingerprint" --seed "$seed" --duration 120 > "$session.log" 2>&1 || { cat "$session.log" >&2; return 1; }
}
pending=()
for seed in "${seeds[@]}"; do
  session="build/sessions/training-seed$seed"
  sessions+=("$session")
  if session_current "$session" "$fingerprint"; then
    echo "+ reusing $session"
  else
    pending+=("$seed")
  fi
done
mkdir -p build/sessions "$(dirname "$out")"
for ((i = 0; i < ${#pending[@]}; i += 2)); do
  batch=("${pending[@]:i:2}")
  echo "+ rendering training walks of seeds ${batch[*]} (120 s each; $((i + ${#batch[@]})) of ${#pending[@]})"
  pids=()
  for seed in "${batch[@]}"; do render "$seed" "build/sessions/training-seed$seed" & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid" || { echo "train-models.sh: rendering a training walk failed" >&2; exit 1; }; done
done
# Squeezed crops stand in for the grazing views one walk shows too few of; eight walks show
# enough (with them: precision 0.987 against 0.989, recall 0.723 against 0.725).
squeeze=()
(( walks > 1 )) && squeeze=(--squeeze none)
echo "+ $wayword train ${sessions[*]} ${squeeze[*]} --out $out"
"$wayword" train "${sessions[@]}" "${squeeze[@]}" --out "$out"
echo "models: $out (load them with --models $out or spotter.models)"
# The trainer keeps 128 models a word (its --max-models), those that stand in best for all
# it learned: several walks' views repeat one another, and with the 24 rendered ones they
# stay under the spotter's cap of 256 (spotter.max_models_per_word).
