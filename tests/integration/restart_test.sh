#!/usr/bin/env bash
# Supervision (system.restart: on-failure): one process is killed with SIGKILL in the middle of
# episode 1 of 3 (wall clock, time_scale 1); datri-launch restarts it with --resume and the run
# completes.
#   restart_test.sh <launcher> <scenario> <process> <domain>
# process: estimator | channel | agent_1 | target | trainer (a scenario with online training)
# Checks, every process: launcher exit 0; report.json lists exactly one restart, of that process,
# in episode 1, and no failure; report.md says so. Then what the process continues:
#   estimator  metrics.json holds episodes 0 and 2 (the one it joined under way is not scored),
#              restarts 1; the report names episode 1 as without metrics
#   channel    every episode scored; the earlier statistics kept as channel.1.json, channel.json
#              has restarts 1
#   agent_1    every episode scored; agent 1 sat episode 1 out (logged), so its records aged
#              past the stale bound there (stale_pct > 0), and episode 2 has valid steps again
#   target     every episode scored, episode ids unbroken; the open episode was ended by the
#              restarted target, and target.json ends with episode 2's end
#   trainer    it resumed from its checkpoint; the versions in progress.jsonl strictly increase
#              across the restart; no agent refused a PolicyWeights sample, and the versions each
#              agent applied strictly increase
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 4 ]] || { usage >&2; exit 2; }
launcher=$1 scenario=$2 process=$3 domain=$4
case "$process" in
  estimator) pattern=datri-estimator ;;
  channel) pattern=datri-channel ;;
  agent_1) pattern="datri-agent.*--id 1" ;;
  target) pattern=datri-target ;;
  trainer) pattern=datri-trainer ;;
  *) echo "restart_test.sh: unknown process '$process' (try --help)" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cd "$root"

"$launcher" --config "$scenario" --set "system.output=$out" --set "system.domain_id=$domain" \
  --set system.time_scale=1 --set system.episodes=3 --set system.restart=on-failure \
  >"$out/log" 2>&1 &
lpid=$!
# Episode 1 (the second) has started: the target logs "episode 2/3 seed".
for _ in $(seq 600); do
  grep -q "episode 2/3 seed" "$out/log" && break
  sleep 0.1
done
grep -q "episode 2/3 seed" "$out/log" || { echo "FAIL: episode 1 never started"; kill "$lpid"; tail -30 "$out/log"; exit 1; }
sleep 2
pid=$(pgrep -P "$lpid" -f -- "$pattern" | head -1 || true)
[[ -n $pid ]] || { echo "FAIL: no '$pattern' child"; kill "$lpid"; exit 1; }
kill -9 "$pid"
wait "$lpid"
rc=$?
grep -E "restarting|resumed|joined episode|interrupted|Episodes without" "$out/log" | head -20
[[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; tail -40 "$out/log"; exit 1; }
grep -q "restarted (1 of 3)" "$out/report/report.md" ||
  { echo "FAIL: report.md does not list the restart"; cat "$out/report/report.md"; exit 1; }

python3 - "$out" "$process" <<'PY'
import json, os, re, sys
out, process = sys.argv[1], sys.argv[2]
r = json.load(open(out + "/report/report.json"))
m = json.load(open(out + "/metrics.json"))
log = open(out + "/log").read()
md = open(out + "/report/report.md").read()
assert r["failures"] == [], r["failures"]
assert len(r["restarts"]) == 1, r["restarts"]
ev = r["restarts"][0]
assert ev["name"] == process and ev["restart"] == 1 and ev["episode"] == 1, ev
assert "SIGKILL" in ev["status"] or "Killed" in ev["status"], ev
procs = {p["name"]: p for p in r["processes"]}
assert procs[process]["restarts"] == 1, procs[process]
ids = [e["episode_id"] for e in m["episodes"]]
print("restart:", ev, "| scored episodes:", ids)
if process == "estimator":
    assert ids == [0, 2], ids
    assert m["restarts"] == 1, m.get("restarts")
    assert r["episodes_missing"] == [1], r["episodes_missing"]
    assert "Episodes without metrics (1 of 3): 1." in md, md
else:
    assert ids == [0, 1, 2], ids
    assert r["episodes_missing"] == [], r["episodes_missing"]
if process == "channel":
    assert os.path.exists(out + "/channel.1.json"), os.listdir(out)
    c = json.load(open(out + "/channel.json"))
    assert c["restarts"] == 1, c.get("restarts")
    assert sum(l["delivered"] for l in c["links"]) > 0, "the restarted channel relayed nothing"
    assert "The channel was restarted 1 time(s)" in md
if process == "agent_1":
    assert "agent 1: joined episode 1" in log, "the restarted agent did not sit episode 1 out"
    e1, e2 = m["episodes"][1], m["episodes"][2]
    assert e1["stale_pct"] > 0, e1
    assert e2["tri_valid_pct"] > 0, e2
if process == "target":
    assert "interrupted by a restart" in log
    t = json.load(open(out + "/target.json"))
    assert t["episode"] == 2 and t["phase"] == "end", t
if process == "trainer":
    assert "trainer: resumed from" in log, "the trainer did not resume from its checkpoint"
    ups = [json.loads(l) for l in open(out + "/trainer/progress.jsonl")]
    vs = [u["version"] for u in ups]
    assert len(vs) >= 2 and all(a < b for a, b in zip(vs, vs[1:])), vs
    refused = re.findall(r"^agent_\d \| .*; ignored$", log, re.M)
    assert not refused, refused
    applied = {}
    for name, v in re.findall(r"^(agent_\d) \| .*applied policy version (\d+)", log, re.M):
        applied.setdefault(name, []).append(int(v))
    for name, seq in applied.items():
        assert all(a < b for a, b in zip(seq, seq[1:])), (name, seq)
    print("progress versions", vs, "applied", applied)
print("PASS:", process, "restarted and the run completed")
PY
