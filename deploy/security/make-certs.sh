#!/usr/bin/env bash
# Makes the DDS Security files of a test deployment: a CA, one certificate and key per process,
# the signed domain governance and one signed permissions document per process.
#   deploy/security/make-certs.sh OUT_DIR [--agents N] [--days D]
#   --agents N  agent identities agent_0 .. agent_<N-1> (default 8)
#   --days D    validity of the certificates and permissions in days (default 365)
# OUT_DIR holds ca.pem (identity and permissions CA), ca.key, governance.xml/.p7s and per process
# (target, channel, estimator, trainer, launcher, channel-load, agent_<i>) a folder with cert.pem,
# key.pem, permissions.xml/.p7s. Use it with system.security: {enabled: true, dir: OUT_DIR} or
# DATRI_DDS_SECURITY=on DATRI_DDS_SECURITY_DIR=OUT_DIR. The CA key signs everything: keep it off
# the machines of a real deployment, and make the files again for one (this CA is a test CA).
set -euo pipefail

usage() { sed -n '2,11{s/^# \{0,1\}//;p}' "$0"; }

out=""
agents=8
days=365
while (( $# > 0 )); do
  case $1 in
    --agents) agents=${2:?--agents needs a count}; shift 2 ;;
    --days) days=${2:?--days needs a number of days}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-certs: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *)
      [[ -z $out ]] || { echo "make-certs: more than one OUT_DIR ('$out', '$1')" >&2; exit 2; }
      out=$1; shift ;;
  esac
done
[[ -n $out ]] || { usage >&2; exit 2; }
[[ $agents =~ ^[0-9]+$ ]] && (( agents >= 1 && agents <= 64 )) ||
  { echo "make-certs: --agents must be in 1..64, got '$agents'" >&2; exit 2; }
[[ $days =~ ^[0-9]+$ ]] && (( days >= 1 )) ||
  { echo "make-certs: --days must be a positive number, got '$days'" >&2; exit 2; }
command -v openssl >/dev/null ||
  { echo "make-certs: openssl not found (deploy/install-deps.sh installs it)" >&2; exit 1; }

# Every DDS domain id a secured participant may join: Cyclone's access control parser refuses
# ids above 230 (the bus itself takes up to 232).
readonly DOMAINS="<domains><id_range><min>0</min><max>230</max></id_range></domains>"
readonly ORG="datri"

# What each process writes and reads, as its code creates publishers and subscribers (target/,
# channel/, estimator/, agents/, trainer/, deploy/launcher/ node code). A process that creates a
# writer or reader not listed here fails to start with security on.
declare -A PUBLISH SUBSCRIBE
PUBLISH[target]="episode target_state"
SUBSCRIBE[target]="agent_state detection channel_stats target_estimate lockstep/observer_ready"
PUBLISH[channel]="link/agent_state link/detection link_clean/agent_state link_clean/detection
                  channel_stats lockstep/step_done"
SUBSCRIBE[channel]="episode agent_state detection"
PUBLISH[estimator]="target_estimate target_track"
SUBSCRIBE[estimator]="episode target_state agent_state detection link/agent_state link/detection
                      lockstep/step_done"
PUBLISH[agent]="agent_state detection transition"
SUBSCRIBE[agent]="episode target_state agent_state detection link/agent_state link/detection
                  link_clean/agent_state link_clean/detection lockstep/step_done policy_weights"
PUBLISH[trainer]="policy_weights"
SUBSCRIBE[trainer]="episode transition"
PUBLISH[launcher]="lockstep/observer_ready"
SUBSCRIBE[launcher]="episode target_state target_estimate target_track channel_stats agent_state
                     detection transition"
# datri-channel-load stands in for the target and the agents in front of a channel.
PUBLISH[channel-load]="episode agent_state detection"
SUBSCRIBE[channel-load]="channel_stats link/agent_state link/detection link_clean/agent_state
                         link_clean/detection"

topics_xml() {
  local t
  for t in $1; do printf '          <topic>datri/%s</topic>\n' "$t"; done
}

# The channel's packets travel in one partition per receiver (dst-<id>, idl/topics.h
# LinkPartition); every other topic in the default partition.
is_link() { [[ $1 == link/* || $1 == link_clean/* ]]; }
# rules_xml publish|subscribe "topics": one rule for the default partition, one for the links.
rules_xml() {
  local kind=$1 t plain="" links=""
  for t in $2; do if is_link "$t"; then links+=" $t"; else plain+=" $t"; fi; done
  if [[ -n $plain ]]; then
    printf '        <%s>\n          <topics>\n%s\n          </topics>\n        </%s>\n' \
      "$kind" "$(topics_xml "$plain")" "$kind"
  fi
  if [[ -n $links ]]; then
    printf '        <%s>\n          <topics>\n%s\n          </topics>\n' "$kind" "$(topics_xml "$links")"
    printf '          <partitions>\n            <partition>dst-*</partition>\n          </partitions>\n'
    printf '        </%s>\n' "$kind"
  fi
}

subject_of() { printf 'CN=%s,O=%s' "$1" "$ORG"; }

make_ca() {
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -days "$days" -subj "/O=$ORG/CN=datri test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -keyout "$out/ca.key" -out "$out/ca.pem" 2>/dev/null
  chmod 600 "$out/ca.key"
}

# ECDSA P-256: the key type both vendors' PKI-DH plugins accept besides RSA-2048.
make_identity() {
  local name=$1 dir=$out/$1
  mkdir -p "$dir"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/key.pem"
  chmod 600 "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/O=$ORG/CN=$name" -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" \
    -CAcreateserial -days "$days" -sha256 -out "$dir/cert.pem" 2>/dev/null
  rm "$dir/cert.csr"
}

# S/MIME with the XML as clear text: the form both vendors' access control plugins read.
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/ca.pem" -inkey "$out/ca.key"
}

# Only authenticated participants join; discovery, liveliness, every RTPS message and every
# topic's data are encrypted; every reader and writer needs a permission.
write_governance() {
  cat > "$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $DOMAINS
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$out/governance.xml" "$out/governance.p7s"
}

# UTC, as the permissions' validity wants it.
utc_in_days() { date -u -d "@$(( $(date +%s) + $1 * 86400 ))" +%Y-%m-%dT%H:%M:%S; }

# `role` is the key of PUBLISH/SUBSCRIBE (agent_<i> -> agent).
write_permissions() {
  local name=$1 role=$2 dir=$out/$1
  cat > "$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject_of "$name")</subject_name>
      <validity>
        <not_before>$(utc_in_days -1)</not_before>
        <not_after>$(utc_in_days "$days")</not_after>
      </validity>
      <allow_rule>
        $DOMAINS
$(rules_xml publish "${PUBLISH[$role]}")
$(rules_xml subscribe "${SUBSCRIBE[$role]}")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

mkdir -p "$out"
make_ca
write_governance
names=(target channel estimator trainer launcher channel-load)
for (( i = 0; i < agents; ++i )); do names+=("agent_$i"); done
for name in "${names[@]}"; do
  role=$name
  [[ $name == agent_* ]] && role=agent
  make_identity "$name"
  write_permissions "$name" "$role"
done
rm -f "$out/ca.srl"
echo "make-certs: CA, governance and ${#names[@]} identities in $out"
