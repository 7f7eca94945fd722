#!/usr/bin/env bash
# The scripted baseline cannot be trained online (its transitions carry no log-probability):
# datri-launch refuses a scenario with system.online_training and system.policy: scripted at
# load, exit 1 with a message naming system.policy, and starts no process (nothing under the
# output folder); the same scenario with its policy file loads. With a datri-trainer binary, the
# trainer refuses scripted agents too, naming system.policy, before it joins the bus.
#   refuse_scripted_training_test.sh <datri-launch> <scenario with online training> [<datri-trainer>]
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 2 ]] || { usage >&2; exit 2; }
launcher=$1 scenario=$2 trainer=${3:-}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; cat "$dir/log"; exit 1; }
expected="system.policy: scripted cannot be trained online (system.online_training is true)"

"$launcher" --config "$scenario" --set system.online_training=true --set system.policy=scripted \
  --set "system.output=$dir/out" > "$dir/log" 2>&1
rc=$?
[[ $rc -eq 1 ]] || fail "datri-launch exit $rc, expected 1"
grep -qF "$expected" "$dir/log" || fail "message does not name system.policy"
[[ ! -e $dir/out ]] || fail "the run started (output folder written)"
# The same file as shipped (a policy file) is a valid scenario.
"$launcher" --config "$scenario" --set system.online_training=true --print-config > "$dir/log" 2>&1 ||
  fail "the scenario with its own policy is refused"

if [[ -n $trainer ]]; then
  "$trainer" --config "$scenario" --set system.online_training=false \
    --set system.policy=scripted --log-level warn > "$dir/log" 2>&1
  rc=$?
  [[ $rc -eq 1 ]] || fail "datri-trainer exit $rc, expected 1"
  grep -qF "system.policy: scripted agents publish no log-probabilities" "$dir/log" ||
    fail "datri-trainer does not name system.policy"
fi
echo "PASS"
