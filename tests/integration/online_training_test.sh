#!/usr/bin/env bash
# Online training through datri-launch: datri-trainer learns from the agents' transitions and
# pushes PolicyWeights; the agents' later transitions carry the new policy_version.
#   online_training_test.sh <launcher> <trainer> <scenario> <domain> [extra --set ...]
# Checks: launcher exit 0; the trainer updated after every episode (versions 1, 2, 3) with finite
# losses and no rejected transitions; a later update trained on transitions of a version the
# trainer published (>= 1); whenever the behaviour version equals the trainer's version before
# the update, the torch actor reproduces the agents' Eigen log-probabilities (|dlogp| < 1e-3,
# hidden states recomputed from zero); the checkpoint and policy file were written and the
# agents logged applying a new version.
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 4 ]] || { usage >&2; exit 2; }
launcher=$1 trainer=$2 scenario=$3 domain=$4
shift 4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$trainer" --config "$scenario" --export-init "$out/init.policy" --log-level warn "$@" ||
  { echo "FAIL: --export-init"; exit 1; }
"$launcher" --config "$scenario" --set "system.output=$out/run" --set "system.domain_id=$domain" \
  --set system.online_training=true --set "system.policy=$out/init.policy" \
  --set system.episodes=3 "$@" >"$out/log" 2>&1
rc=$?
grep -E "datri-trainer\] \[info\] update|applied policy" "$out/log"
[[ $rc -eq 0 ]] || { echo "FAIL: launcher exit $rc"; tail -40 "$out/log"; exit 1; }
grep -Eq "applied policy version [1-9]" "$out/log" || { echo "FAIL: no agent applied a new version"; exit 1; }
[[ -s $out/run/trainer/checkpoint.pt && -s $out/run/trainer/latest.policy ]] ||
  { echo "FAIL: checkpoint or policy file missing"; ls -la "$out/run/trainer"; exit 1; }
python3 - "$out/run/trainer/progress.jsonl" <<'PY'
import json, math, sys
ups = [json.loads(l) for l in open(sys.argv[1])]
assert [u["version"] for u in ups] == [1, 2, 3], [u["version"] for u in ups]
for u in ups:
    for k in ("policy_loss", "value_loss", "entropy", "approx_kl"):
        assert math.isfinite(u[k]), (k, u)
    assert u["rejected"] == 0, u
    assert u["sequences"] >= 2 and u["steps"] > 0, u
later = [v for u in ups[1:] for v in u["behaviour_versions"]]
assert max(later) >= 1, f"agents never used trainer weights: {later}"
on_policy = [u for u in ups if u["behaviour_versions"] == [u["version"] - 1]]
assert on_policy, "no on-policy update"
for u in on_policy:
    assert u["sequence_max_abs_log_ratio"] < 1e-3, u
print("updates:", [(u["version"], u["behaviour_versions"], "%.2g" % u["sequence_max_abs_log_ratio"],
                    round(u["value_loss"], 3)) for u in ups])
PY
