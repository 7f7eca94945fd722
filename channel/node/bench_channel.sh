#!/usr/bin/env bash
# Added latency of datri-channel (wall release - scheduled release) under load: 16, 8 and 2 agents
# at 30 Hz each, played by datri-channel-load, then ddsperf ping/pong at 30 Hz as the DDS floor.
# Usage: channel/node/bench_channel.sh BUILD_DIR [DURATION_S]
#   BUILD_DIR holds channel/node/datri-channel and datri-channel-load (Release, Cyclone DDS on).
# Results: <out>/agents<N>/channel.json (added_latency_wall_ms p50/p99/n) and the logs.
set -euo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
build=$(cd "${1:?usage: bench_channel.sh BUILD_DIR [DURATION_S]}" && pwd)
duration=${2:-20}
repo=$(cd "$(dirname "$0")/../.." && pwd)
out=${BENCH_OUT:-$(mktemp -d /tmp/bench_channel.XXXXXX)}
export CYCLONEDDS_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

run_case() {
  local n=$1 dir="$out/agents$1"
  mkdir -p "$dir"
  local set=(--set env.num_agents="$n" --set system.output="$dir" --set system.dds=cyclonedds)
  "$build/channel/node/datri-channel" --config "$repo/deploy/scenarios/bench16.yaml" "${set[@]}" \
    >"$dir/channel.log" 2>&1 &
  local ch=$!
  "$build/channel/node/datri-channel-load" --config "$repo/deploy/scenarios/bench16.yaml" \
    "${set[@]}" --duration-s "$duration" >"$dir/load.log" 2>&1 || true
  wait "$ch" || true
  echo "== $n agents x 30 Hz"
  grep -h "channel-load: published\|added latency" "$dir/load.log" "$dir/channel.log" | sed 's/^.*\] //'
}

run_case 16
run_case 8
run_case 2

if command -v ddsperf >/dev/null; then
  echo "== ddsperf ping 30Hz size 256 (loopback, unicast)"
  ddsperf -D $((duration + 2)) pong >"$out/pong.log" 2>&1 &
  pong=$!
  sleep 1
  ddsperf -D "$duration" ping 30Hz size 256 >"$out/ping.log" 2>&1 || true
  wait "$pong" || true
  # ddsperf prints one line per second (round-trip times of that second's 30 pings): summarise
  # the per-second 50% and 99% over the run (median and worst second), in us.
  col() { grep "size 256 mean" "$out/ping.log" | sed -n "s/.* $1 \([0-9.]*\)us.*/\1/p" | sort -g; }
  med() { awk '{v[NR] = $1} END {if (NR) print v[int((NR + 1) / 2)]; else print "n/a"}'; }
  echo "round trip, $(col 50% | wc -l) one-second windows: p50 median $(col 50% | med) us;" \
    "p99 median $(col 99% | med) us, worst $(col 99% | tail -1) us; max $(col max | tail -1) us"
fi
echo "results in $out"
