#!/usr/bin/env bash
# Creates an enclave in an SROS2 keystore (what `ros2 security create_enclave KEYSTORE NAME`
# makes): a prime256v1 key and an identity certificate CN=NAME signed by the identity CA, links
# to the CA certificates and the governance, and permissions signed by the permissions CA.
#
#   scripts/security/create_enclave.sh KEYSTORE NAME [--domain ID|MIN-MAX] [--permissions FILE]
#
# Without --permissions the enclave gets SROS2's default policy: every topic and service
# (rt/*, rq/*, rr/*, ros_discovery_info) allowed. With --permissions FILE, FILE is a DDS
# permissions XML (the project's, from `graph_permissions`: scripts/security/project_keystore.sh);
# its validity dates are set from the new certificate, as SROS2 does.
source "$(dirname "$0")/lib.sh"

[[ $# -ge 2 ]] || die "usage: create_enclave.sh KEYSTORE NAME [--domain ID|MIN-MAX] [--permissions FILE]"
keystore="$1"
name="$2"
shift 2
domain="${ROS_DOMAIN_ID:-0}"
permissions=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --domain) domain="${2:?--domain needs a value}"; shift 2 ;;
    --permissions) permissions="${2:?--permissions needs a file}"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done
is_keystore "$keystore" || die "$keystore is not a keystore (run create_keystore.sh first)"
check_enclave_name "$name"

rel="${name#/}"
dir="$keystore/enclaves/${rel:+$rel}"
dir="${dir%/}"
mkdir -p "$dir"
# Relative links, as SROS2 makes them, so the keystore can be moved.
up="$(realpath --relative-to="$dir" "$keystore")"
ln -sfn "$up/public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
ln -sfn "$up/public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
ln -sfn "$up/enclaves/governance.p7s" "$dir/governance.p7s"

if [[ ! -f "$dir/cert.pem" || ! -f "$dir/key.pem" ]]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem.tmp"
  # PKCS#8, unencrypted: rustdds reads no encrypted key (nor does SROS2 write one).
  openssl pkcs8 -topk8 -nocrypt -in "$dir/key.pem.tmp" -out "$dir/key.pem"
  rm -f "$dir/key.pem.tmp"
  chmod 600 "$dir/key.pem"
  # -subj separates fields with /, so the slashes of the name are escaped.
  openssl req -new -key "$dir/key.pem" -subj "/CN=${name//\//\\/}" -out "$dir/cert.csr" 2>/dev/null ||
    die "openssl req failed for CN=$name"
  ext="$(mktemp)"
  echo "basicConstraints=critical,CA:FALSE" >"$ext"
  openssl x509 -req -in "$dir/cert.csr" -sha256 -days 3650 \
    -CA "$keystore/public/identity_ca.cert.pem" -CAkey "$keystore/private/identity_ca.key.pem" \
    -set_serial "0x$(openssl rand -hex 16)" -extfile "$ext" -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr" "$ext"
fi

not_before="$(cert_date "$dir/cert.pem" startdate)"
not_after="$(cert_date "$dir/cert.pem" enddate)"
xml="$dir/permissions.xml"
if [[ -n "$permissions" ]]; then
  [[ -f "$permissions" ]] || die "permissions file $permissions not found"
  sed -e "s|<not_before>[^<]*</not_before>|<not_before>$not_before</not_before>|" \
    -e "s|<not_after>[^<]*</not_after>|<not_after>$not_after</not_after>|" \
    "$permissions" >"$xml"
  grep -q "<subject_name>CN=$name</subject_name>" "$xml" ||
    die "$permissions grants nothing to CN=$name (its <subject_name> must be CN=$name)"
else
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
XML
    domains_xml "$domain" "          "
    cat <<XML
        </domains>
        <publish>
          <topics>
            <topic>rt/*</topic>
            <topic>rq/*</topic>
            <topic>rr/*</topic>
            <topic>ros_discovery_info</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>rt/*</topic>
            <topic>rq/*</topic>
            <topic>rr/*</topic>
            <topic>ros_discovery_info</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } >"$xml"
fi
smime_sign "$keystore" "$xml" "$dir/permissions.p7s"
echo "enclave $name created in $dir"
