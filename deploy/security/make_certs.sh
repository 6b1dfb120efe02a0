#!/usr/bin/env bash
# Creates the DDS Security material of a run in DIR (default deploy/security/run):
#   ca_cert.pem / ca_key.pem            a certificate authority (ECDSA P-256) that signs the
#                                       identities and the governance / permissions documents
#   <role>_cert.pem / <role>_key.pem    one identity per role: learner, actor, monitor, bench
#   governance.smime                    every domain: no unauthenticated participants, join
#                                       access control, discovery, liveliness, topic metadata
#                                       and data encrypted (AES-GCM)
#   permissions_<role>.smime            what each role may do (default DENY):
#       learner  publishes copo_policy, copo_heartbeat; subscribes copo_fragments, copo_heartbeat
#       actor    publishes copo_fragments, copo_heartbeat; subscribes copo_policy, copo_heartbeat
#       monitor  subscribes copo_heartbeat only (sees who is alive and how far the run is)
#       bench    publishes and subscribes bench_* only (tests/bench/copo_transport_bench)
# Use the same DIR on every host (copy it; ca_key.pem need not leave the machine that made it)
# and pass `--secure DIR` to copo_learner / copo_actor / deploy/train.sh.
# Options: --days N (validity, default 3650), --force (replace existing material).
set -euo pipefail
DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/run" DAYS=3650 FORCE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --days) DAYS="${2:?--days needs a number}"; shift 2 ;;
    --force) FORCE=1; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    -*) echo "make_certs.sh: unknown option '$1'" >&2; exit 2 ;;
    *) DIR="$1"; shift ;;
  esac
done
[[ "$DAYS" =~ ^[0-9]+$ ]] && [ "$DAYS" -ge 1 ] || { echo "make_certs.sh: --days '$DAYS' is not a positive number" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make_certs.sh: openssl is needed (apt-get install openssl)" >&2; exit 1; }
if [ -e "$DIR/ca_cert.pem" ] && [ "$FORCE" -eq 0 ]; then
  echo "make_certs.sh: $DIR already holds security material (--force replaces it)" >&2
  exit 1
fi
mkdir -p "$DIR"
umask 077  # private keys readable by the owner only
cd "$DIR"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

# A certificate authority: signs identities and documents (identity CA = permissions CA).
openssl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
openssl req -x509 -new -key ca_key.pem -sha256 -days "$DAYS" -subj "/O=copo/CN=copo_ca" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -out ca_cert.pem 2> /dev/null

ROLES=(learner actor monitor bench)
for role in "${ROLES[@]}"; do
  openssl ecparam -name prime256v1 -genkey -noout -out "${role}_key.pem"
  openssl req -new -key "${role}_key.pem" -subj "/O=copo/CN=copo_${role}" -out "$TMP/$role.csr"
  openssl x509 -req -in "$TMP/$role.csr" -CA ca_cert.pem -CAkey ca_key.pem -CAcreateserial \
    -sha256 -days "$DAYS" -out "${role}_cert.pem" 2> /dev/null
done
rm -f ca_cert.srl

cat > "$TMP/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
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
XML

# Validity of the grants: from now (UTC) for DAYS days.
NOT_BEFORE="$(date -u +%Y-%m-%dT%H:%M:%S)"
NOT_AFTER="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"
topics() { for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; }
rule() {  # rule publish|subscribe topic...
  local kind="$1"; shift
  printf '        <%s><topics>%s</topics><partitions><partition>*</partition></partitions></%s>\n' \
    "$kind" "$(topics "$@")" "$kind"
}
grant() {  # grant ROLE <rules...>
  local role="$1"; shift
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="copo_${role}">
      <subject_name>CN=copo_${role},O=copo</subject_name>
      <validity><not_before>${NOT_BEFORE}</not_before><not_after>${NOT_AFTER}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$(printf '%s' "$*")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}
grant learner "$(rule publish copo_policy copo_heartbeat)
$(rule subscribe copo_fragments copo_heartbeat)" > "$TMP/permissions_learner.xml"
grant actor "$(rule publish copo_fragments copo_heartbeat)
$(rule subscribe copo_policy copo_heartbeat)" > "$TMP/permissions_actor.xml"
grant monitor "$(rule subscribe copo_heartbeat)" > "$TMP/permissions_monitor.xml"
grant bench "$(rule publish 'bench_*')
$(rule subscribe 'bench_*')" > "$TMP/permissions_bench.xml"

sign() { openssl smime -sign -in "$1" -text -out "$2" -signer ca_cert.pem -inkey ca_key.pem; }
sign "$TMP/governance.xml" governance.smime
for role in "${ROLES[@]}"; do sign "$TMP/permissions_$role.xml" "permissions_$role.smime"; done
chmod 644 ./*_cert.pem ca_cert.pem ./*.smime
echo "make_certs.sh: security material for roles ${ROLES[*]} in $DIR (valid $DAYS days)"
