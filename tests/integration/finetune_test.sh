#!/usr/bin/env bash
# Online fine-tuning of the shipped policy (deploy/scenarios/smoke_training.yaml): datri-trainer
# reads system.trainer_config, starts from the policy's version with critic-only updates (the
# policy file carries no critic), then updates the actor.
#   finetune_test.sh <launcher> <scenario> <domain> [launcher flags...]
# (e.g. --set system.policy=...: a residual policy, whose agents' log-probabilities the trainer
# reproduces only by adding each transition's base action).
# Checks: launcher exit 0; the trainer config was read; versions continue from the policy file's
# one by one; the first 2 updates are critic-only with KL 0 and the actor unchanged (the agents'
# log-probabilities under those versions equal the trainer's, |dlogp| < 1e-3), the later ones are
# actor updates; losses finite; no rejected transitions.
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 3 ]] || { usage >&2; exit 2; }
launcher=$1 scenario=$2 domain=$3
shift 3
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cd "$root"
"$launcher" --config "$scenario" --set "system.output=$out/run" --set "system.domain_id=$domain" \
  --set system.episodes=4 "$@" >"$out/log" 2>&1
rc=$?
grep -E "datri-trainer\] \[info\] (update|trainer config|the first)" "$out/log"
[[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; tail -40 "$out/log"; exit 1; }
grep -q "trainer config from .*online_finetune.yaml" "$out/log" ||
  { echo "FAIL: system.trainer_config not read"; exit 1; }
python3 - "$out/run/trainer/progress.jsonl" <<'PY'
import json, math, sys
ups = [json.loads(l) for l in open(sys.argv[1])]
assert len(ups) == 4, len(ups)
v0 = ups[0]["version"] - 1
assert v0 > 0, "expected to start from a trained policy"
assert [u["version"] for u in ups] == [v0 + 1 + k for k in range(4)], [u["version"] for u in ups]
assert [u["critic_only"] for u in ups] == [True, True, False, False], [u["critic_only"] for u in ups]
for u in ups:
    for k in ("policy_loss", "value_loss", "entropy", "approx_kl"):
        assert math.isfinite(u[k]), (k, u)
    assert u["rejected"] == 0, u
for u in ups[:2]:
    assert u["approx_kl"] == 0.0, u
# The actor did not move in the warm-up: wherever the behaviour version is the trainer's
# version before the update, or a warm-up version, the log-probabilities match.
warmup_versions = {v0, v0 + 1, v0 + 2}
for u in ups[:3]:
    if u["behaviour_versions"] and set(u["behaviour_versions"]) <= warmup_versions:
        assert u["sequence_max_abs_log_ratio"] < 1e-3, u
print("updates:", [(u["version"], u["critic_only"], u["behaviour_versions"], round(u["approx_kl"], 5),
                    round(u["value_loss"], 3)) for u in ups])
PY
