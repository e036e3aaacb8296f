#!/bin/sh
# The smoother table of docs/BENCHMARKS.md: every solver of bench_smoother on the
# four datasets the smoother issue names, one process per row (so peak RSS is the
# solver's own), pinned to one core; each row is the run of median total time out of
# three (the machines are shared and noisy). Usage: run_smoother_bench.sh [build/bin] [N]
set -eu
bin=${1:-build/bin}
every=${2:-100}
data=${WAYWORD_SHARED_DATA:-../shared/data}/slam/isam_kaess
if [ ! -d "$data" ]; then
	echo "run_smoother_bench: $data is absent (the shared SLAM datasets); nothing to measure" >&2
	exit 1
fi
echo "| dataset | solver | total s | median step ms | p99 step ms | max step ms | final chi2 | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|"
for dataset in manhattanOlson3500 victoriaPark city10000 sphere2500; do
	for solver in wayword wayword-batch ceres-batch ceres-every; do
		runs=""
		for attempt in 1 2 3; do
			row=$(taskset -c 0 "$bin/bench_smoother" "$data/$dataset.txt" $solver $every) ||
				row="| $dataset.txt | $solver | failed | | | | | |"
			runs="$runs$row
"
		done
		# Column 4 of the row (after the leading '|') is the total time.
		printf '%s' "$runs" | sort -t'|' -k4,4g | sed -n 2p
	done
done
