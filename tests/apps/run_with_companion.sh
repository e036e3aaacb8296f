#!/usr/bin/env bash
# wayword run publishing over DDS with `wayword companion` in a second process, on
# loopback only (tests/data/cyclonedds_loopback.xml) and a domain of this test's own:
# the companion must receive every map the run published (reliable) and end with
# the run's landmarks; a companion started after the first landmark was published must
# get the map as it stands at once (transient local) and end with the same landmarks.
set -euo pipefail
wayword=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
export CYCLONEDDS_URI="file://$data/cyclonedds_loopback.xml"
export ROS_DOMAIN_ID=$(( 20 + $$ % 60 ))
prefix="rt/wayword_test_$$"
"$wayword" companion --duration 900 --prefix "$prefix" --map-out "$work/received.txt" >"$work/companion.out" 2>"$work/companion.err" &
companion=$!
trap 'kill $companion 2>/dev/null || true' EXIT
# A second companion that dies mid-run (SIGKILL): the run must not notice.
"$wayword" companion --duration 900 --prefix "$prefix" >/dev/null 2>&1 &
victim=$!
sleep 1
"$wayword" run sim:duration=15 --out "$work/run" --prefix "$prefix" --quiet >"$work/run.out" 2>&1 &
run=$!
sleep 2
kill -KILL $victim 2>/dev/null || true
# The late joiner: only once the first companion has seen landmark 0 (so it exists).
late=""
for _ in $(seq 1 600); do
  if grep -q '^+ 0 ' "$work/companion.out" 2>/dev/null; then
    "$wayword" companion --duration 900 --prefix "$prefix" --map-out "$work/late.txt" >"$work/late.out" 2>"$work/late.err" &
    late=$!
    break
  fi
  kill -0 $run 2>/dev/null || break
  sleep 0.1
done
trap 'kill $companion $late 2>/dev/null || true' EXIT
wait $run
# Time for the last maps in flight to arrive: under a loaded machine (tests run in
# parallel) 2 s once lost the last of them.
sleep 5
kill -TERM $companion 2>/dev/null || true   # killed here, not by --duration: sanitizer builds run slowly
wait $companion
[[ -n $late ]] && { kill -TERM $late 2>/dev/null || true; wait $late; }
trap - EXIT
maps=$(sed -n 's/.*"maps": \([0-9]*\).*/\1/p' "$work/run/stats.json")
received=$(sed -n 's/^companion: \([0-9]*\) maps.*/\1/p' "$work/companion.err")
sent_landmarks=$(grep -c '^[0-9]' "$work/run/landmarks.txt" || true)
got_landmarks=$(grep -c '^[0-9]' "$work/received.txt" || true)
echo "run published $maps maps with $sent_landmarks landmarks; the companion received $received maps, $got_landmarks landmarks"
[[ -n $maps && $maps -gt 0 ]] || { echo "the run published no map"; cat "$work/run.out"; exit 1; }
[[ $received == "$maps" ]] || { echo "maps lost"; cat "$work/companion.err"; exit 1; }
[[ $got_landmarks == "$sent_landmarks" ]] || { echo "landmarks differ"; exit 1; }
[[ -n $late ]] || { echo "the run published no landmark while it ran: no late joiner could be tested"; exit 1; }
late_received=$(sed -n 's/^companion: \([0-9]*\) maps.*/\1/p' "$work/late.err")
late_landmarks=$(grep -c '^[0-9]' "$work/late.txt" || true)
echo "the late companion received $late_received maps, $late_landmarks landmarks; its first line: $(head -1 "$work/late.out")"
[[ -n $late_received && $late_received -ge 1 ]] || { echo "the late companion received no map"; cat "$work/late.err"; exit 1; }
head -1 "$work/late.out" | grep -q '^+ 0 ' || { echo "the late companion did not get the landmark published before it joined first"; exit 1; }
[[ $late_landmarks == "$sent_landmarks" ]] || { echo "the late companion ended with other landmarks"; exit 1; }
