#!/usr/bin/env bash
# The pipeline rows of docs/BENCHMARKS.md: text-SLAM on the default simulated session
# as fast as possible (throughput, memory) with a companion subscribed over DDS in a
# second process (delivery and publish-to-receive latency), and paced at real time on
# a 120-second session (frame-to-map-published latency as a device would see it).
# DDS on loopback only. Usage: run_pipeline_bench.sh [build/bin] [OUT_DIR]
set -euo pipefail
bin=${1:-build/bin}
out=${2:-build/bench-pipeline}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out" build/sessions
export CYCLONEDDS_URI="file://$here/../data/cyclonedds_loopback.xml"
export ROS_DOMAIN_ID=$(( 100 + $$ % 100 ))
default=build/sessions/default-seed1
[[ -f $default/rgb.txt ]] || "$bin/wayword" sim --out "$default" --seed 1
short=build/sessions/short-120s
[[ -f $short/rgb.txt ]] || "$bin/wayword" sim --out "$short" --seed 2 --duration 120

field() { sed -n "s/.*\"$2\": {\"count\": [0-9]*, \"median_ms\": \([0-9.]*\), \"p99_ms\": \([0-9.]*\), \"max_ms\": \([0-9.]*\)}.*/\1 \2 \3/p" "$1"; }
number() { sed -n "s/.*\"$2\": \([0-9.]*\).*/\1/p" "$1" | head -1; }

"$bin/wayword" companion --duration 900 --map-out "$out/received.txt" >"$out/companion.out" 2>"$out/companion.err" &
companion=$!
sleep 1
"$bin/wayword" run "$default" --out "$out/fast" --quiet >"$out/fast.log" 2>&1
sleep 2
kill -TERM $companion; wait $companion || true
"$bin/wayword" run "$short" --out "$out/paced" --paced --no-publish --quiet >"$out/paced.log" 2>&1

s=$out/fast/stats.json p=$out/paced/stats.json
echo "| measurement | value |"
echo "|---|---|"
echo "| default session: $(number "$s" stream_seconds) s of device time | $(number "$s" wall_seconds) s wall, $(number "$s" faster_than_real_time)x real time |"
echo "| spot a frame (median / p99 / max ms) | $(field "$s" spot) |"
echo "| map a frame or its words (median / p99 / max ms) | $(field "$s" map) |"
echo "| peak RSS | $(( $(number "$s" peak_rss_kib) / 1024 )) MiB |"
echo "| maps published / received by the companion | $(sed -n 's/.*"maps": \([0-9]*\).*/\1/p' "$s") / $(sed -n 's/^companion: \([0-9]*\) maps.*/\1/p' "$out/companion.err") |"
echo "| DDS publish-to-receive, loopback (median / p99 / max ms) | $(sed -n 's/.*latency median \([0-9.]*\) ms, p99 \([0-9.]*\) ms, max \([0-9.]*\) ms.*/\1 \2 \3/p' "$out/companion.err") |"
echo "| paced at real time, 120 s session: frame in -> map published (median / p99 / max ms) | $(field "$p" frame_to_published) |"
echo "| paced: frames dropped before the spotter | $(number "$p" frames_dropped_spotter) of $(number "$p" rgb_frames) |"
