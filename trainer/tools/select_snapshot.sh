#!/usr/bin/env bash
# Evaluates every policy snapshot of a training run (datri-train --snapshot-every) with
# datri-eval and picks the best by a downstream metric. The training return does not track RMSE
# or validity (the paper's Fig. 4 caption says as much), so the last update is not necessarily
# the policy to ship. Use a validation seed here and report the chosen policy on another seed.
#
#   trainer/tools/select_snapshot.sh RUN_DIR [--episodes E] [--seed S] [--by rmse|tri_valid]
#                                    [--min-valid PCT] [--bin DIR] [--threads T]
#
#   RUN_DIR        a datri-train output folder (env.yaml, snapshots/*.policy, final.policy)
#   --episodes E   evaluation episodes per snapshot (default 400)
#   --seed S       evaluation seed (default 1000, a validation seed: the tables use 1)
#   --by M         rmse (lowest RMSE, default) or tri_valid (highest validity)
#   --min-valid P  with --by rmse: only snapshots with tri valid >= P % qualify (default 0)
#   --bin DIR      directory holding datri-eval (default: build/trainer/tools)
#
# Writes RUN_DIR/selection.md (one row per snapshot) and RUN_DIR/selection.json, copies the
# winner to RUN_DIR/selected.policy and prints its name. Exit 2 on bad arguments, 1 when
# no snapshot qualifies.
set -euo pipefail
export OPENBLAS_NUM_THREADS=1
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
run="" episodes=400 seed=1000 by=rmse min_valid=0 bin="$repo/build/trainer/tools" threads=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --episodes) episodes="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --by) by="$2"; shift 2 ;;
    --min-valid) min_valid="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "select_snapshot.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    *) [[ -z $run ]] || { echo "select_snapshot.sh: one RUN_DIR only" >&2; exit 2; }; run="$1"; shift ;;
  esac
done
[[ -n $run ]] || { echo "select_snapshot.sh: RUN_DIR missing (see --help)" >&2; exit 2; }
[[ $by == rmse || $by == tri_valid ]] || { echo "select_snapshot.sh: --by must be rmse or tri_valid" >&2; exit 2; }
[[ -x $bin/datri-eval ]] || { echo "select_snapshot.sh: $bin/datri-eval not found (use --bin)" >&2; exit 2; }
[[ -f $run/env.yaml ]] || { echo "select_snapshot.sh: $run/env.yaml not found (not a datri-train folder?)" >&2; exit 2; }
shopt -s nullglob
snaps=("$run"/snapshots/*.policy)
[[ -f $run/final.policy ]] && snaps+=("$run/final.policy")
(( ${#snaps[@]} )) || { echo "select_snapshot.sh: no snapshots in $run/snapshots (datri-train --snapshot-every)" >&2; exit 1; }

mkdir -p "$run/selection"
jsons=()
for p in "${snaps[@]}"; do
  name=$(basename "$p" .policy)
  "$bin/datri-eval" --config "$run/env.yaml" --policy "$p" --name "$name" --episodes "$episodes" \
    --seed "$seed" --threads "$threads" --quiet --json "$run/selection/$name.json" >/dev/null
  jsons+=("$run/selection/$name.json")
  echo "select_snapshot.sh: evaluated $name" >&2
done
python3 - "$run" "$by" "$min_valid" "${jsons[@]}" <<'PY'
import json, os, shutil, sys
run, by, min_valid = sys.argv[1], sys.argv[2], float(sys.argv[3])
rows = []
for f in sys.argv[4:]:
    d = json.load(open(f))
    rows.append((d["method"], d["rmse_m"]["mean"], d["tri_valid_pct"]["mean"],
                 d["track_loss"]["mean"], f))
ok = [r for r in rows if r[2] >= min_valid] if by == "rmse" else rows
with open(os.path.join(run, "selection.md"), "w") as md:
    md.write("| snapshot | RMSE (m) | Tri Valid (%) | Track Loss |\n|---|---|---|---|\n")
    for r in rows:
        md.write(f"| {r[0]} | {r[1]:.3f} | {r[2]:.1f} | {r[3]:.1f} |\n")
if not ok:
    print(f"select_snapshot.sh: no snapshot has tri valid >= {min_valid} %", file=sys.stderr)
    sys.exit(1)
best = min(ok, key=lambda r: r[1]) if by == "rmse" else max(ok, key=lambda r: r[2])
path = os.path.join(run, "snapshots", best[0] + ".policy")
if not os.path.exists(path):
    path = os.path.join(run, best[0] + ".policy")
shutil.copyfile(path, os.path.join(run, "selected.policy"))
json.dump({"by": by, "min_valid": min_valid, "selected": best[0], "rows": [
    {"snapshot": r[0], "rmse_m": r[1], "tri_valid_pct": r[2], "track_loss": r[3]} for r in rows]},
    open(os.path.join(run, "selection.json"), "w"), indent=2)
print(f"{best[0]}: RMSE {best[1]:.3f} m, tri valid {best[2]:.1f} % -> {run}/selected.policy")
PY
