#!/usr/bin/env bash
# DDS Security on the whole system: a lockstep run with every process secured (certificates
# from deploy/security/make-certs.sh) is the unsecured run, trace byte for byte and metrics.json
# key for key; an unsecured participant reads ground truth during the unsecured run and nothing
# during the secured one; a run whose estimator may not publish its estimates fails, naming the
# topic; a scenario that mixes vendors is refused before any process starts.
#   security_test.sh <datri-launch> <datri_security_peer> <scenario> <mixed scenario> <domain>
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -eq 5 ]] || { usage >&2; exit 2; }
launcher=$1 peer=$2 scenario=$3 mixed=$4 domain=$5
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
vendor=$(sed -n 's/^ *dds: *\([a-z]*\).*/\1/p' "$scenario" | head -1)

fail() { echo "FAIL: $*"; exit 1; }

"$root/deploy/security/make-certs.sh" "$out/certs" --agents 2 >"$out/certs.log" 2>&1 ||
  { cat "$out/certs.log"; fail "make-certs.sh"; }
secured=(--set system.security.enabled=true --set "system.security.dir=$out/certs")

# run NAME [--set ...]: a lockstep run of two episodes into $out/NAME, its log $out/NAME.log,
# while an unsecured participant listens to datri/target_state ($out/NAME.eaves).
run() {
  local name=$1
  shift
  "$peer" sub "$vendor" "$domain" - eaves 12 >"$out/$name.eaves" 2>&1 &
  local eaves=$!
  sleep 1
  "$launcher" --config "$scenario" --lockstep --trace "$out/$name.csv" \
    --set "system.output=$out/$name" --set "system.domain_id=$domain" \
    --set system.episodes=2 "$@" >"$out/$name.log" 2>&1
  local rc=$?
  wait "$eaves"
  return $rc
}

run plain || { tail -20 "$out/plain.log"; fail "unsecured run"; }
run secured "${secured[@]}" || { tail -30 "$out/secured.log"; fail "secured run"; }

# Every process of the run was secured, under its own name.
for p in target channel estimator agent_0 agent_1 launcher; do
  grep -q "$p: DDS $vendor domain $domain, DDS Security as $p" "$out/secured.log" ||
    fail "$p did not run secured"
done
cmp -s "$out/plain.csv" "$out/secured.csv" || fail "secured trace differs from the unsecured one"
python3 - "$out/plain/metrics.json" "$out/secured/metrics.json" <<'EOF' || fail "metrics differ"
import json, sys
def flat(node, path=""):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from flat(v, f"{path}.{k}" if path else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from flat(v, f"{path}[{i}]")
    else:
        yield path, node
plain, secured = (dict(flat(json.load(open(f)))) for f in sys.argv[1:])
diff = [k for k in sorted(plain.keys() | secured.keys()) if plain.get(k) != secured.get(k)]
for k in diff[:10]:
    print(f"  {k}: unsecured {plain.get(k)!r}, secured {secured.get(k)!r}")
sys.exit(1 if diff or not plain else 0)
EOF

# The listener is not deaf: it reads the unsecured run's ground truth.
grep -q '^tag ' "$out/plain.eaves" || { cat "$out/plain.eaves"; fail "eavesdropper read nothing of the unsecured run"; }
! grep -q '^tag ' "$out/secured.eaves" || { cat "$out/secured.eaves"; fail "eavesdropper read the secured run"; }

# The estimator's permissions without datri/target_estimate, validly signed by the CA.
cp -r "$out/certs" "$out/denied"
perm=$out/denied/estimator/permissions
sed -i '/<publish>/,/<\/publish>/{/datri\/target_estimate/d}' "$perm.xml"
openssl smime -sign -text -in "$perm.xml" -out "$perm.p7s" -signer "$out/denied/ca.pem" \
  -inkey "$out/denied/ca.key" || fail "signing the reduced permissions"
"$launcher" --config "$scenario" --lockstep --set "system.output=$out/denied_run" \
  --set "system.domain_id=$domain" --set system.episodes=2 --set system.security.enabled=true \
  --set "system.security.dir=$out/denied" >"$out/denied.log" 2>&1 &&
  fail "a run whose estimator may not publish its estimates succeeded"
grep -qE "cannot create (a writer on|topic) 'datri/target_estimate'" "$out/denied.log" ||
  { tail -20 "$out/denied.log"; fail "the refused writer is not named"; }

# Mixed vendors: a configuration error, before any process runs.
"$launcher" --config "$mixed" --lockstep --set "system.output=$out/mixed" \
  --set "system.domain_id=$domain" "${secured[@]}" >"$out/mixed.log" 2>&1 &&
  fail "a secured mixed-vendor scenario was accepted"
grep -q "system.security.enabled: DDS Security needs one vendor for every process" "$out/mixed.log" ||
  { tail -5 "$out/mixed.log"; fail "the mixed-vendor refusal does not name system.security.enabled"; }

rows=$(($(wc -l <"$out/secured.csv") - 1))
echo "PASS: $vendor secured run = unsecured run ($rows trace rows, metrics.json equal), eavesdropper" \
  "read $(awk '/^tag/ {n += $3} END {print n + 0}' "$out/plain.eaves") samples unsecured and 0" \
  "secured, denied writer named, mixed vendors refused"
