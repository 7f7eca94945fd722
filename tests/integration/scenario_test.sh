#!/usr/bin/env bash
# Multi-process integration tests through datri-launch.
#   scenario_test.sh <launcher> <scenario> <mode> <domain> [extra --set ...]
# mode: smoke   exit 0, every episode scored, no agent rejected an input; with DATRI_EVAL (the
#               datri-eval binary) set, the run's mean tri valid within 15 points and its mean
#               RMSE within 1.5x + 0.5 m of the vectorized simulator's on the same episodes
#               (scenario seed; the same draws, other timing)
#       channel smoke + delivered latency and drop rate against the configured channel
#       kill    kill agent 1 mid-run: the launcher must exit non-zero and name agent_1
#       kill_estimator  kill -9 the estimator after its first episode: the launcher exits
#               non-zero, and metrics.json (written after every episode) still holds that
#               episode
#       late_estimator  a second datri-estimator (DATRI_ESTIMATOR) joins in the middle of
#               episode 0: it scores episodes 1 and 2 only (no phantom of the one it joined)
#       stall   stop the channel (SIGSTOP) for 1.5 s in the first episode, at real time: the run
#               completes, the estimator's held records reach AoI > 1 s and the steps that used
#               them are flagged stale (metrics.json stale_pct > 0, counted as not valid), and
#               the report gives the AoI percentiles and the stale share
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 4 ]] || { usage >&2; exit 2; }
launcher=$1 scenario=$2 mode=$3 domain=$4
shift 4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
args=(--config "$scenario" --set "system.output=$out" --set "system.domain_id=$domain" "$@")

# wait_for_log PATTERN TENTHS: until the launcher's log holds PATTERN, at most TENTHS x 0.1 s.
wait_for_log() {
  for _ in $(seq "$2"); do
    grep -q "$1" "$out/log" && return 0
    sleep 0.1
  done
  return 1
}
# child_of PID NAME: the pid of PID's child whose command line matches NAME, or nothing.
child_of() { pgrep -P "$1" -f -- "$2" || true; }

if [[ $mode == kill ]]; then
  "$launcher" "${args[@]}" --set system.episodes=3 >"$out/log" 2>&1 &
  lpid=$!
  for _ in $(seq 100); do
    apid=$(pgrep -P "$lpid" -f -- "datri-agent.*--id 1" || true)
    [[ -n $apid ]] && break
    sleep 0.1
  done
  sleep 5
  [[ -n ${apid:-} ]] && kill -9 "$apid"
  wait "$lpid"
  rc=$?
  cat "$out/log" | tail -5
  [[ $rc -ne 0 ]] || { echo "FAIL: launcher exited 0 after a killed agent"; exit 1; }
  grep -q "agent_1" "$out/report/report.md" || { echo "FAIL: report does not name agent_1"; exit 1; }
  grep -q "signal" "$out/report/report.md" || { echo "FAIL: report does not give the signal"; exit 1; }
  echo "PASS: launcher exit $rc, agent_1 reported"
  exit 0
fi

if [[ $mode == kill_estimator ]]; then
  "$launcher" "${args[@]}" --set system.episodes=4 >"$out/log" 2>&1 &
  lpid=$!
  wait_for_log "estimator: episode 0 steps" 600
  epid=$(child_of "$lpid" datri-estimator)
  [[ -n $epid ]] || { echo "FAIL: no datri-estimator child"; kill "$lpid"; exit 1; }
  kill -9 "$epid"
  wait "$lpid"
  rc=$?
  [[ $rc -ne 0 ]] || { echo "FAIL: launcher exited 0 after a killed estimator"; exit 1; }
  python3 - "$out/metrics.json" <<'PY' || exit 1
import json, sys
m = json.load(open(sys.argv[1]))
ids = [e["episode_id"] for e in m["episodes"]]
print("episodes in metrics.json after the kill:", ids)
assert ids and ids[0] == 0 and len(ids) < 4, ids
PY
  echo "PASS: launcher exit $rc, finished episodes kept"
  exit 0
fi

if [[ $mode == late_estimator ]]; then
  [[ -n ${DATRI_ESTIMATOR:-} ]] || { echo "FAIL: DATRI_ESTIMATOR not set"; exit 1; }
  "$launcher" "${args[@]}" --set system.time_scale=1 --set system.episodes=3 >"$out/log" 2>&1 &
  lpid=$!
  wait_for_log "episode 1/3 seed" 300
  sleep 2
  "$DATRI_ESTIMATOR" --config "$scenario" --set "system.output=$out/late" \
    --set "system.domain_id=$domain" --set system.time_scale=1 --set system.episodes=3 \
    "$@" >"$out/late.log" 2>&1 &
  xpid=$!
  wait "$lpid"
  rc=$?
  for _ in $(seq 100); do kill -0 "$xpid" 2>/dev/null || break; sleep 0.1; done
  kill "$xpid" 2>/dev/null
  wait "$xpid"
  [[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; tail -20 "$out/log"; exit 1; }
  grep -q "joined episode 0" "$out/late.log" || { echo "FAIL: no late join logged"; cat "$out/late.log"; exit 1; }
  python3 - "$out/late/metrics.json" <<'PY' || exit 1
import json, sys
m = json.load(open(sys.argv[1]))
ids = [e["episode_id"] for e in m["episodes"]]
print("late estimator scored episodes", ids)
assert ids == [1, 2], ids
PY
  echo "PASS: the late estimator scored only whole episodes"
  exit 0
fi

if [[ $mode == stall ]]; then
  "$launcher" "${args[@]}" --set system.time_scale=1 --set system.episodes=2 >"$out/log" 2>&1 &
  lpid=$!
  wait_for_log "episode 1/2 seed" 300
  cpid=$(child_of "$lpid" datri-channel)
  [[ -n $cpid ]] || { echo "FAIL: no datri-channel child"; kill "$lpid"; exit 1; }
  sleep 1.5
  kill -STOP "$cpid"
  sleep 1.5
  kill -CONT "$cpid"
  wait "$lpid"
  rc=$?
  [[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; tail -20 "$out/log"; exit 1; }
  python3 - "$out/metrics.json" <<'PY' || exit 1
import json, sys
m = json.load(open(sys.argv[1]))
aoi = m["estimator_aoi_ms"]
stale = [e["stale_pct"] for e in m["episodes"]]
print("AoI ms", aoi, "stale % per episode", stale)
assert aoi["max"] > 1000, "the stop did not age the held records"
assert stale[0] > 0, "no stale step in the stalled episode"
PY
  grep -q "stale steps" "$out/report/report.md" || { echo "FAIL: report has no stale share"; exit 1; }
  echo "PASS: stalled channel flagged stale"
  exit 0
fi

"$launcher" "${args[@]}" >"$out/log" 2>&1
rc=$?
tail -4 "$out/log"
[[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; cat "$out/log"; exit 1; }
# Nothing a clean run exchanges is malformed: every agent ends every episode with no rejected
# input (messages of a neighbouring episode at the boundaries are dropped, not rejected).
ends=$(grep -c "rejected inputs so far" "$out/log")
[[ $ends -gt 0 ]] || { echo "FAIL: no agent reported its episode end"; exit 1; }
if grep "rejected inputs so far [1-9]" "$out/log"; then echo "FAIL: agents rejected inputs"; exit 1; fi
grep -q "output: $out" "$out/report/scenario.yaml" || { echo "FAIL: no resolved scenario.yaml"; exit 1; }
if [[ -n ${DATRI_EVAL:-} ]]; then
  seed=$(sed -n 's/^ *seed: *\([0-9]*\).*/\1/p' "$scenario" | head -1)
  "$DATRI_EVAL" --config "$scenario" --episodes 2 --envs 1 --threads 1 --seed "${seed:-1}" -q \
    --json "$out/sim.json" >"$out/eval.log" 2>&1 || { echo "FAIL: datri-eval"; cat "$out/eval.log"; exit 1; }
fi
python3 - "$out" "$mode" <<'PY'
import json, math, os, sys
out, mode = sys.argv[1], sys.argv[2]
m = json.load(open(out + "/metrics.json"))
r = json.load(open(out + "/report/report.json"))
eps = m["episodes"]
assert len(eps) == 2, f"expected 2 episodes, got {len(eps)}"
assert all(e["steps"] > 0 for e in eps), eps
assert max(e["visibility_pct"] for e in eps) > 0, "no visibility at all"
assert r["failures"] == [], r["failures"]
if os.path.exists(out + "/sim.json"):
    sim = json.load(open(out + "/sim.json"))
    valid = sum(e["tri_valid_pct"] for e in eps) / len(eps)
    sim_valid = sim["tri_valid_pct"]["mean"]
    assert abs(valid - sim_valid) <= 15, f"tri valid {valid:.1f} % vs the simulator's {sim_valid:.1f} %"
    rmses = [e["rmse_m"] for e in eps if e["has_rmse"]]
    assert rmses, "no episode with an RMSE"
    rmse, sim_rmse = sum(rmses) / len(rmses), sim["rmse_m"]["mean"]
    assert rmse <= 1.5 * sim_rmse + 0.5, f"RMSE {rmse:.2f} m vs the simulator's {sim_rmse:.2f} m"
    print(f"simulator on the same episodes: tri valid {sim_valid:.1f} %, RMSE {sim_rmse:.2f} m")
print("episodes:", [(round(e["rmse_m"], 3), round(e["tri_valid_pct"], 1), round(e["visibility_pct"], 1)) for e in eps])
if mode == "channel":
    c = json.load(open(out + "/channel.json"))
    sent = sum(l["sent"] for l in c["links"]); lost = sum(l["dropped_loss"] for l in c["links"])
    p = lost / sent
    bound = 4 * math.sqrt(0.1 * 0.9 / sent)
    assert abs(p - 0.1) < bound, f"drop rate {p:.3f} vs 0.1 +- {bound:.3f} (n={sent})"
    # Delivered packets: lognormal(100 ms, 30 ms) latency, minus the out-of-order arrivals the
    # hold discards (biases the delivered mean low by a few ms), plus DDS/timer delays scaled by
    # time_scale. Reference band measured in-process: 93..100 ms; tolerance +-12 ms.
    for l in c["links"]:
        assert 80 <= l["latency_mean_ms"] <= 120, f"link {l['src']}->{l['dst']} mean latency {l['latency_mean_ms']:.1f} ms"
        assert l["mean_aoi_ms"] > 50, l
    print(f"drop rate {p:.3f} (n={sent}), latency means", [round(l["latency_mean_ms"], 1) for l in c["links"]],
          "added latency", c["added_latency_wall_ms"])
PY
