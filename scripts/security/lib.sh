# Shared by the keystore scripts (sourced, not run). Plain openssl, no ROS installation needed.
# The keystore layout is SROS2's (`ros2 security create_keystore` / `create_enclave`):
#   KEYSTORE/public/{ca.cert.pem, identity_ca.cert.pem -> ca.cert.pem, permissions_ca.cert.pem -> ca.cert.pem}
#   KEYSTORE/private/{ca.key.pem, identity_ca.key.pem -> ca.key.pem, permissions_ca.key.pem -> ca.key.pem}
#   KEYSTORE/enclaves/{governance.xml, governance.p7s}
#   KEYSTORE/enclaves/<enclave>/{cert.pem, key.pem, permissions.xml, permissions.p7s,
#                                identity_ca.cert.pem ->, permissions_ca.cert.pem ->, governance.p7s ->}
set -euo pipefail

die() {
  echo "$(basename "$0"): error: $*" >&2
  exit 1
}

command -v openssl >/dev/null || die "openssl is not installed (apt-get install openssl)"

# The domain ids a document covers: "7" or "0-232" (SROS2 uses ROS_DOMAIN_ID, default 0).
# Prints the XML <domains> element's content.
domains_xml() {
  local spec="$1" indent="$2"
  if [[ "$spec" =~ ^([0-9]+)-([0-9]+)$ ]]; then
    printf '%s<id_range>\n%s  <min>%s</min>\n%s  <max>%s</max>\n%s</id_range>\n' \
      "$indent" "$indent" "${BASH_REMATCH[1]}" "$indent" "${BASH_REMATCH[2]}" "$indent"
  elif [[ "$spec" =~ ^[0-9]+$ ]]; then
    printf '%s<id>%s</id>\n' "$indent" "$spec"
  else
    die "bad domain spec '$spec' (expected ID or MIN-MAX)"
  fi
}

# Signs XML file $2 into $3 (S/MIME, detached, -text) with the permissions CA of keystore $1.
smime_sign() {
  local keystore="$1" in="$2" out="$3"
  openssl smime -sign -text -in "$in" -out "$out.tmp" \
    -signer "$keystore/public/permissions_ca.cert.pem" \
    -inkey "$keystore/private/permissions_ca.key.pem" 2>/dev/null ||
    die "openssl smime could not sign $in"
  mv "$out.tmp" "$out"
}

is_keystore() {
  local k="$1"
  [[ -f "$k/public/permissions_ca.cert.pem" && -f "$k/public/identity_ca.cert.pem" &&
    -f "$k/private/permissions_ca.key.pem" && -f "$k/private/identity_ca.key.pem" &&
    -f "$k/enclaves/governance.p7s" ]]
}

# rcl's enclave name rule (that of a namespace): /, or /tok/tok with [A-Za-z_][A-Za-z0-9_]*.
check_enclave_name() {
  [[ "$1" == "/" || "$1" =~ ^(/[A-Za-z_][A-Za-z0-9_]*)+$ ]] ||
    die "invalid enclave name '$1' (absolute, tokens of letters, digits and _, e.g. /w0/arena_sim)"
}

# The date openssl prints (notBefore=Dec 16 18:00:00 2026 GMT) as XML dateTime.
cert_date() {
  local cert="$1" which="$2" text
  text="$(openssl x509 -in "$cert" -noout "-$which" | cut -d= -f2-)"
  date -u -d "$text" +%Y-%m-%dT%H:%M:%S
}
