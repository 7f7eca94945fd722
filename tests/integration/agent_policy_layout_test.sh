#!/usr/bin/env bash
# datri-agent refuses a policy file whose recorded observation layout differs from the
# scenario's even where the sizes agree: the shipped policy (trained without the monocular
# fallback) with env.observation.monocular_fallback on. It must exit non-zero, name the field
# and the block, and accept the same policy without the switch.
#   agent_policy_layout_test.sh <datri-agent> <scenario> <policy> <domain>
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 4 ]] || { usage >&2; exit 2; }
agent=$1 scenario=$2 policy=$3 domain=$4
common=(--config "$scenario" --id 0 --set "system.domain_id=$domain"
        --set "system.policy=$policy")
out=$(timeout 30 "$agent" "${common[@]}" --set env.observation.monocular_fallback=true 2>&1)
rc=$?
echo "$out"
[[ $rc -ne 0 && $rc -ne 124 ]] || {
  echo "FAIL: datri-agent exit $rc with a mismatched layout"; exit 1; }
want="system.policy: observation block 3 is triangulation\[5\] in the policy file, "
want+="triangulation_or_monocular\[5\]"
grep -q "$want" <<<"$out" || {
  echo "FAIL: the error does not name the field and the block"; exit 1; }
# Without the switch the agent starts and waits for the scenario's other processes.
timeout 3 "$agent" "${common[@]}" >/dev/null 2>&1
rc=$?
[[ $rc -eq 124 ]] || {
  echo "FAIL: datri-agent exit $rc with the matching layout (expected to run)"; exit 1; }
echo "PASS"
