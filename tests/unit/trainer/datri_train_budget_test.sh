#!/usr/bin/env bash
# datri-train needs a budget: with none (no --steps / --wall, none in the run file) it exits 2
# before writing anything, naming the flags that set one; a budget in the run file is enough;
# --forever cannot be combined with a budget, and a --forever run ends at SIGINT (as Ctrl-C) after
# the update under way, exit 0, with the checkpoint and the policy saved, as its message says; a
# budgeted run stopped so exits 130 with the checkpoint and interrupted.policy, no final.policy.
#   datri_train_budget_test.sh <datri-train>
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
train=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export OPENBLAS_NUM_THREADS=1
fail() { echo "FAIL: $*"; exit 1; }
cat > "$dir/run.yaml" <<'YAML'
env: {curriculum: {pinned_level: 0}, episode_s: 1.0}
trainer: {rollout_length: 16, sequence_length: 8, num_epochs: 1, num_minibatches: 1,
          num_threads: 1}
run: {envs: 4, env_threads: 1, checkpoint_every: 0}
YAML

for args in "" "--config $dir/run.yaml" "--config $dir/run.yaml --steps 0 --wall 0"; do
  # shellcheck disable=SC2086
  "$train" $args --out "$dir/none" --quiet > "$dir/none.log" 2>&1
  rc=$?
  [[ $rc -eq 2 ]] || { cat "$dir/none.log"; fail "no budget ($args): exit $rc, expected 2"; }
  grep -q "error: no budget: give --steps N .* --wall SECONDS.*--forever" "$dir/none.log" ||
    { cat "$dir/none.log"; fail "no budget ($args): message does not name --steps, --wall, --forever"; }
  [[ ! -e $dir/none ]] || fail "no budget ($args): the run folder was written"
done

"$train" --config "$dir/run.yaml" --set run.steps=16 --out "$dir/file" --quiet > "$dir/file.log" 2>&1 ||
  { cat "$dir/file.log"; fail "run.steps in the run file not taken as the budget"; }
[[ -s $dir/file/final.policy ]] || fail "budgeted run wrote no policy"

"$train" --config "$dir/run.yaml" --forever --steps 16 --out "$dir/both" > "$dir/both.log" 2>&1
rc=$?
[[ $rc -eq 2 ]] && grep -q "excludes" "$dir/both.log" ||
  { cat "$dir/both.log"; fail "--forever with --steps: exit $rc, expected 2 naming the conflict"; }

# interrupt NAME ARGS...: runs datri-train into $dir/NAME, sends SIGINT after two updates, sets rc.
interrupt() {
  local name=$1
  shift
  "$train" --config "$dir/run.yaml" "$@" --out "$dir/$name" --quiet > "$dir/$name.log" 2>&1 &
  local pid=$!
  for _ in $(seq 600); do
    [[ $(wc -l 2>/dev/null < "$dir/$name/curves.csv" || echo 0) -ge 3 ]] && break
    sleep 0.1
  done
  kill -INT "$pid"
  wait "$pid"
  rc=$?
}

interrupt forever --forever
[[ $rc -eq 0 ]] || { cat "$dir/forever.log"; fail "--forever after SIGINT: exit $rc"; }
grep -q "until Ctrl-C" "$dir/forever.log" || fail "--forever does not say how to stop"
grep -q "stopped (interrupted)" "$dir/forever.log" || { cat "$dir/forever.log"; fail "not stopped by SIGINT"; }
[[ -s $dir/forever/checkpoint.pt && -s $dir/forever/final.policy ]] ||
  fail "SIGINT did not save checkpoint.pt and final.policy"

# A run with a budget stopped before it is spent: exit 130, the checkpoint and
# interrupted.policy, and no final.policy (which scripts take for a finished run).
interrupt cut --steps 100000
[[ $rc -eq 130 ]] || { cat "$dir/cut.log"; fail "budgeted run after SIGINT: exit $rc, expected 130"; }
[[ -s $dir/cut/checkpoint.pt && -s $dir/cut/interrupted.policy ]] ||
  { cat "$dir/cut.log"; fail "SIGINT did not save checkpoint.pt and interrupted.policy"; }
[[ ! -e $dir/cut/final.policy ]] || fail "an interrupted budgeted run wrote final.policy"
grep -q "resume" "$dir/cut.log" || fail "an interrupted run does not say how to continue"
echo "PASS"
