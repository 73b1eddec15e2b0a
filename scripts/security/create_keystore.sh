#!/usr/bin/env bash
# Creates an SROS2 keystore (what `ros2 security create_keystore KEYSTORE` makes): one
# self-signed prime256v1 CA serving as identity CA and permissions CA, and the domain
# governance document (SROS2's default: authenticated participants only, discovery and
# liveliness encrypted, RTPS signed, every topic access-controlled and its submessages
# encrypted; one departure, see the comment below), signed. SROS_METADATA_PROTECTION and
# SROS_DATA_PROTECTION (ENCRYPT, SIGN, NONE) override the two topic protection kinds, for
# experiments.
#
#   scripts/security/create_keystore.sh KEYSTORE [--domain ID|MIN-MAX]
#
# --domain: the domain ids the governance covers (default $ROS_DOMAIN_ID, else 0, as SROS2).
# An existing keystore is left as it is (the script says so and exits 0).
source "$(dirname "$0")/lib.sh"

[[ $# -ge 1 ]] || die "usage: create_keystore.sh KEYSTORE [--domain ID|MIN-MAX]"
keystore="$1"
shift
domain="${ROS_DOMAIN_ID:-0}"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --domain) domain="${2:?--domain needs a value}"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done

if is_keystore "$keystore"; then
  echo "keystore $keystore exists; left as it is"
  exit 0
fi
mkdir -p "$keystore"/{public,private,enclaves}
chmod 700 "$keystore/private"

if [[ ! -f "$keystore/private/ca.key.pem" ]]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$keystore/private/ca.key.pem.tmp"
  openssl pkcs8 -topk8 -nocrypt -in "$keystore/private/ca.key.pem.tmp" \
    -out "$keystore/private/ca.key.pem"
  rm -f "$keystore/private/ca.key.pem.tmp"
  chmod 600 "$keystore/private/ca.key.pem"
  openssl req -x509 -new -key "$keystore/private/ca.key.pem" -sha256 -days 3650 \
    -subj "/CN=sros2CA" \
    -addext "basicConstraints=critical,CA:TRUE,pathlen:1" \
    -out "$keystore/public/ca.cert.pem" 2>/dev/null
fi
for role in identity_ca permissions_ca; do
  ln -sfn ca.cert.pem "$keystore/public/$role.cert.pem"
  ln -sfn ca.key.pem "$keystore/private/$role.key.pem"
done

gov="$keystore/enclaves/governance.xml"
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
XML
  domains_xml "$domain" "        "
  cat <<XML
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <!-- One departure from SROS2's default governance: data_protection_kind NONE, with
             metadata_protection_kind ENCRYPT, so every submessage (payload included) is still
             encrypted and authenticated, but the payload is not encrypted a second time. With
             data_protection_kind ENCRYPT, rustdds 0.15.1 delivers the sim's sensor_frame to
             no controller and ros2-client's service replies to no client (lock-step trials and
             set_genome never complete): docs/model-notes/graph.md, "DDS security". -->
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>${SROS_METADATA_PROTECTION:-ENCRYPT}</metadata_protection_kind>
          <data_protection_kind>${SROS_DATA_PROTECTION:-NONE}</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
} >"$gov"
smime_sign "$keystore" "$gov" "$keystore/enclaves/governance.p7s"
echo "keystore $keystore created (governance for domain $domain)"
