#!/bin/sh
# tdswitch-certs DIR [--days N] [--agents a,b,...] [--org NAME] [--keep-ca]
#
# Makes the DDS Security files of a tdswitch deployment with openssl (docs/deploy.md, "Security"):
#   DIR/ca_cert.pem, DIR/ca_key.pem        the CA (prime256v1). Keep ca_key.pem off the nodes.
#   DIR/governance.xml, governance.p7s     the domain's rules, signed by the CA
#   DIR/<identity>/cert.pem, key.pem       one identity per role, signed by the CA
#   DIR/<identity>/permissions.xml, .p7s   what that identity may publish and subscribe, signed
#   DIR/discovery.key, <identity>/discovery.key  the deployment's discovery secret (64 hex digits):
#                                          seals each participant's run id and role in SPDP
# Identities: plant, launcher, monitor, controller-<agent> and switch-<agent> for every agent, and
# switch-team. Agents (default): diana,sharon (hallway) and invader,defender (territory).
# A role "controller/diana" uses DIR/controller-diana (runtime/security.hpp).
#
# Permissions (topics tdswitch_*, partitions tdswitch.*):
#   plant       publishes EpisodeStart, AgentObservation, EpisodeResult, LoopStats;
#               subscribes AgentCommand, EpisodeReport, SwitchDecision
#   controller  publishes AgentCommand and EpisodeReport only in its agent's partition
#               (tdswitch.*.agent.<agent>), LoopStats; subscribes EpisodeStart, AgentObservation,
#               SwitchDecision
#   switch      publishes SwitchDecision, LoopStats; subscribes EpisodeStart, EpisodeReport, EpisodeResult
#   launcher    publishes nothing; subscribes LoopStats (it only announces itself)
#   monitor     publishes nothing; subscribes every topic (named one by one: a topic "*" is not
#               matched by the access control plugin of Cyclone 0.10 at topic creation)
# DDS permissions are per topic and partition, not per key: the per-agent partitions are what keep
# controller-diana from writing sharon's commands and reports (the plant and the switch read each
# agent only in its partition and drop another agent's key there).
#
# Exit 0 on success, 2 on bad arguments, 1 when openssl fails. Re-running replaces every file
# (a new CA: every node needs the new DIR), unless --keep-ca: then the CA already in DIR signs new
# governance, identities and permissions (renewal, a new agent) and the nodes keep trusting it.
set -eu

usage() { echo "usage: tdswitch-certs DIR [--days N] [--agents a,b,...] [--org NAME] [--keep-ca] | --version" >&2; exit 2; }
# The version and commit, from tdswitch_version.py, which the build writes beside the executables.
version() {
  f="$(dirname "$0")/tdswitch_version.py"
  v=$(sed -n 's/^VERSION = "\(.*\)"$/\1/p' "$f" 2>/dev/null || true)
  c=$(sed -n 's/^COMMIT = "\(.*\)"$/\1/p' "$f" 2>/dev/null || true)
  if [ -z "$v" ]; then echo "tdswitch-certs: error: cannot read the version from $f" >&2; exit 1; fi
  echo "tdswitch-certs $v (commit $c)"
}
[ $# -ge 1 ] || usage
case "$1" in -h|--help) sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; --version) version; exit 0 ;; -*) usage ;; esac
DIR=$1; shift
DAYS=365
AGENTS=diana,sharon,invader,defender
ORG=tdswitch
KEEP_CA=0
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [ $# -ge 2 ] || usage; DAYS=$2; shift 2 ;;
    --agents) [ $# -ge 2 ] || usage; AGENTS=$2; shift 2 ;;
    --org) [ $# -ge 2 ] || usage; ORG=$2; shift 2 ;;
    --keep-ca) KEEP_CA=1; shift ;;
    *) usage ;;
  esac
done
case "$DAYS" in ''|*[!0-9]*) echo "tdswitch-certs: --days $DAYS: not a positive whole number" >&2; exit 2 ;; esac
[ "$DAYS" -ge 1 ] || { echo "tdswitch-certs: --days must be at least 1" >&2; exit 2; }
for a in $(echo "$AGENTS" | tr ',' ' '); do
  case "$a" in *[!A-Za-z0-9._-]*|'') echo "tdswitch-certs: --agents: '$a' is not an agent name" >&2; exit 2 ;; esac
done
case "$ORG" in *[!A-Za-z0-9._\ -]*|'') echo "tdswitch-certs: --org: letters, digits, space . _ - only" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "tdswitch-certs: openssl not found (apt-get install openssl)" >&2; exit 1; }

mkdir -p "$DIR"
umask 077
cd "$DIR"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
ossl() { openssl "$@" >>"$log" 2>&1 || { echo "tdswitch-certs: openssl $1 failed:" >&2; cat "$log" >&2; exit 1; }; }

# The CA.
if [ "$KEEP_CA" -eq 1 ]; then
  [ -s ca_key.pem ] && [ -s ca_cert.pem ] || { echo "tdswitch-certs: --keep-ca: no ca_key.pem and ca_cert.pem in $DIR" >&2; exit 2; }
else
  ossl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
  ossl req -new -x509 -key ca_key.pem -out ca_cert.pem -days "$DAYS" -subj "/C=NL/O=$ORG/CN=$ORG CA"
fi

# The discovery secret (runtime/sealed_identity.hpp). DDS Security leaves SPDP in clear, so each
# participant's run id and role are sealed with it; certificates travel in clear and are no key.
# One per deployment, copied into every identity folder; --keep-ca keeps it.
if [ "$KEEP_CA" -eq 0 ] || [ ! -s discovery.key ]; then
  ossl rand -hex -out discovery.key 32
fi

NOT_BEFORE=$(date -u +%Y-%m-%dT%H:%M:%S)
NOT_AFTER=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)

sign() {  # $1: xml -> $1 without .xml + .p7s
  ossl smime -sign -in "$1" -text -out "${1%.xml}.p7s" -signer ca_cert.pem -inkey ca_key.pem
}

cat > governance.xml <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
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
sign governance.xml

topics() {  # $1: publish|subscribe, $2: partition expression, then topic names
  kind=$1; partition=$2; shift 2
  [ $# -gt 0 ] || return 0
  echo "        <$kind>"
  echo "          <topics>"
  for t in "$@"; do
    if [ "$t" = "*" ]; then echo "            <topic>*</topic>"; else echo "            <topic>tdswitch_$t</topic>"; fi
  done
  echo "          </topics>"
  echo "          <partitions><partition>$partition</partition></partitions>"
  echo "        </$kind>"
}

# $1: identity (file name and CN); $2: topics published (space-separated); $3: topics subscribed;
# $4, $5 (controllers): topics published only in the agent's partition, the agent.
identity() {
  id=$1
  mkdir -p "$id"
  ossl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem"
  ossl req -new -key "$id/key.pem" -out "$id/req.csr" -subj "/C=NL/O=$ORG/CN=$id"
  ossl x509 -req -in "$id/req.csr" -CA ca_cert.pem -CAkey ca_key.pem -CAcreateserial -days "$DAYS" -out "$id/cert.pem"
  rm -f "$id/req.csr"
  cp discovery.key "$id/discovery.key"
  # Exactly as openssl prints it in RFC 2253: any other form fails participant creation.
  subject=$(openssl x509 -in "$id/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"$id\">"
    echo "      <subject_name>$subject</subject_name>"
    echo "      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>"
    echo '      <allow_rule>'
    echo '        <domains><id_range><min>0</min><max>230</max></id_range></domains>'
    # shellcheck disable=SC2086
    topics publish 'tdswitch.*' $2
    # shellcheck disable=SC2086
    [ $# -lt 5 ] || topics publish "tdswitch.*.agent.$5" $4
    # shellcheck disable=SC2086
    topics subscribe 'tdswitch.*' $3
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$id/permissions.xml"
  sign "$id/permissions.xml"
  chmod 644 "$id/cert.pem" "$id/permissions.xml" "$id/permissions.p7s"
}

identity plant "EpisodeStart AgentObservation EpisodeResult LoopStats" "AgentCommand EpisodeReport SwitchDecision"
identity launcher "" "LoopStats"
identity monitor "" "EpisodeStart AgentObservation AgentCommand EpisodeReport SwitchDecision LoopStats EpisodeResult"
for a in $(echo "$AGENTS" | tr ',' ' '); do
  identity "controller-$a" "LoopStats" "EpisodeStart AgentObservation SwitchDecision" "AgentCommand EpisodeReport" "$a"
  identity "switch-$a" "SwitchDecision LoopStats" "EpisodeStart EpisodeReport EpisodeResult"
done
identity switch-team "SwitchDecision LoopStats" "EpisodeStart EpisodeReport EpisodeResult"
rm -f ca_cert.srl
chmod 644 ca_cert.pem governance.xml governance.p7s
echo "tdswitch-certs: CA and $(ls -d */ | wc -l) identities in $(pwd) (valid $DAYS days, until $NOT_AFTER UTC)"
