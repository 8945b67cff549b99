#!/usr/bin/env bash
# Checks deploy/secure/cyclonedds-secure.xml end to end on this host (docs/security.md): makes
# fresh test credentials, builds a small DDS program (probe/), and shows that two valid identities
# communicate while these are refused: a participant without security, a certificate from another
# CA, identities without a grant for a topic, permissions signed by another CA, expired
# permissions, a missing GRASPD_IDENTITY. About 40 s; prints PASS/FAIL per case and exits non-zero
# if any case fails.
#   check.sh [--keep]   (--keep: leave the credentials, logs and probe in the printed folder)
# Environment: GRASPD_CHECK_DOMAIN (default 97), the DDS domain the check runs on.
# Needs: openssl, cc, idlc (cyclonedds-tools), cyclonedds-dev; ddsperf is used when present.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
base_xml=$here/../cyclonedds.xml
secure_xml=$here/cyclonedds-secure.xml
keep=0
[ "${1:-}" = --keep ] && keep=1
domain=${GRASPD_CHECK_DOMAIN:-97}

work=$(mktemp -d /tmp/graspd-security-check.XXXXXX)
if [ "$keep" = 1 ]; then
  trap 'echo "kept: $work"' EXIT
else
  trap 'rm -rf "$work"' EXIT
fi

"$here/make-credentials.sh" --test-identities "$work/creds" >"$work/make-credentials.log"
mkdir -p "$work/probe"
(cd "$work/probe" && idlc "$here/probe/probe_msg.idl" &&
  cc -O1 -o security-probe "$here/probe/probe.c" probe_msg.c -I. -lddsc)
probe=$work/probe/security-probe

export PROBE_DOMAIN=$domain GRASPD_SECURE_DIR=$work/creds
secure=file://$secure_xml
plain=file://$base_xml
failures=0

result() {  # NAME OK(0/1) DETAIL
  if [ "$2" = 0 ]; then echo "PASS  $1 ($3)"; else echo "FAIL  $1 ($3)"; failures=$((failures + 1)); fi
}

# as URI IDENTITY -- ARGS...: runs the probe with that configuration and identity ("-" = none)
as() {
  local uri=$1 id=$2
  shift 3
  if [ "$id" = - ]; then
    env -u GRASPD_IDENTITY CYCLONEDDS_URI="$uri" "$probe" "$@"
  else
    CYCLONEDDS_URI="$uri" GRASPD_IDENTITY="$id" "$probe" "$@"
  fi
}

# pair TAG TOPIC SUB_URI SUB_ID PUB_URI PUB_ID: a reader for 6 s, a writer for 5 s; logs in $work
pair() {
  local tag=$1 topic=$2
  as "$3" "$4" -- sub "$topic" 6 >"$work/$tag.sub.out" 2>"$work/$tag.sub.err" &
  local sub_pid=$!
  sleep 0.5
  as "$5" "$6" -- pub "$topic" 5 >"$work/$tag.pub.out" 2>"$work/$tag.pub.err" || true
  wait "$sub_pid" || true
}
received() { sed -n 's/^received //p' "$work/$1.sub.out"; }
first_sample() { sed -n 's/^first sample after //p' "$work/$1.sub.out"; }

# refused TAG ID pub|sub TOPIC: the probe must exit 3 (refused by DDS Security)
refused() {
  local rc=0
  as "$secure" "$2" -- "$3" "$4" 0.1 >"$work/$1.out" 2>"$work/$1.err" || rc=$?
  result "$2 may not $3 $4" "$([ "$rc" = 3 ] && echo 0 || echo 1)" \
    "$(grep -v ': ok$' "$work/$1.out" | head -1)"
}

echo "DDS Security check on domain $domain (profile $secure_xml)"

pair valid graspd/v1/depth_frame "$secure" graspd "$secure" client
n=$(received valid)
result "client -> graspd on graspd/v1/depth_frame" "$([ "${n:-0}" -gt 0 ] && echo 0 || echo 1)" \
  "received ${n:-none}, first after $(first_sample valid)"

pair plain_sub graspd/v1/depth_frame "$plain" - "$secure" client
n=$(received plain_sub)
result "participant without security does not receive" "$([ "${n:-1}" = 0 ] && echo 0 || echo 1)" \
  "received ${n:-none}"

pair plain_pub graspd/v1/depth_frame "$secure" graspd "$plain" -
n=$(received plain_pub)
result "participant without security cannot send" "$([ "${n:-1}" = 0 ] && echo 0 || echo 1)" \
  "received ${n:-none}"

pair rogue graspd/v1/depth_frame "$secure" graspd "$secure" rogue
n=$(received rogue)
msg=$(grep -m1 -o 'Certificate not valid[^;]*' "$work/rogue.sub.err" || true)
result "certificate from another CA is refused" \
  "$([ "${n:-1}" = 0 ] && [ -n "$msg" ] && echo 0 || echo 1)" "received ${n:-none}; graspd logs: ${msg:-nothing}"

refused outsider_pub outsider pub graspd/v1/depth_frame
refused outsider_sub outsider sub graspd/v1/grasp_result
rc=0
as "$secure" outsider -- pub outsider/check 0.1 >"$work/outsider_own.out" 2>&1 || rc=$?
result "outsider joins the domain, on its own topic" "$rc" "exit $rc"
refused client_internal client sub graspd/v1/internal/frame
refused client_result client pub graspd/v1/grasp_result
refused perception_frame perception sub graspd/v1/depth_frame

# "forged": the client's valid certificate with permissions for every topic, signed by a
# permissions CA of its own (and that CA's governance): it may create what it likes locally,
# but graspd rejects its permissions in the handshake.
c=$work/creds
mkdir -p "$c/forged" "$work/forged-ca"
cp "$c/client/cert.pem" "$c/client/key.pem" "$c/client/identity_ca.pem" "$c/forged/"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$work/forged-ca/key.pem" 2>/dev/null
openssl req -x509 -new -key "$work/forged-ca/key.pem" -out "$c/forged/permissions_ca.pem" -days 30 \
  -subj "/CN=forged permissions CA" -addext "keyUsage=critical,digitalSignature,keyCertSign"
sed 's#<topic>[^<]*</topic>#<topic>*</topic>#' "$c/client/permissions.xml" >"$work/forged-ca/permissions.xml"
for doc in "$work/forged-ca/permissions.xml" "$c/ca/governance.xml"; do
  openssl smime -sign -in "$doc" -text -out "$c/forged/$(basename "$doc" .xml).p7s" \
    -signer "$c/forged/permissions_ca.pem" -inkey "$work/forged-ca/key.pem"
done
pair forged graspd/v1/internal/frame "$secure" forged "$secure" graspd
n=$(received forged)
msg=$(grep -h -m1 -o 'permissions from plugin: Failed to parse PKCS7[^:]*' "$work"/forged.*.err | head -1 || true)
result "permissions signed by another CA are refused" \
  "$([ "${n:-1}" = 0 ] && [ -n "$msg" ] && echo 0 || echo 1)" "received ${n:-none}; logs: ${msg:-nothing}"

# "expired": the client's identity with a grant whose validity ended (signed by the real CA).
mkdir -p "$c/expired"
cp "$c/client"/*.pem "$c/client/governance.p7s" "$c/expired/"
sed -e 's#<not_before>[^<]*#<not_before>2020-01-01T00:00:00Z#' \
    -e 's#<not_after>[^<]*#<not_after>2021-01-01T00:00:00Z#' "$c/client/permissions.xml" >"$c/expired/permissions.xml"
openssl smime -sign -in "$c/expired/permissions.xml" -text -out "$c/expired/permissions.p7s" \
  -signer "$c/ca/permissions_ca.pem" -inkey "$c/ca/permissions_ca.key"
rc=0
as "$secure" expired -- pub graspd/v1/depth_frame 0.1 >"$work/expired.out" 2>"$work/expired.err" || rc=$?
msg=$(grep -m1 -o 'Permissions validity period expired[^(]*' "$work/expired.err" || true)
result "expired permissions: no participant" "$([ "$rc" = 1 ] && [ -n "$msg" ] && echo 0 || echo 1)" \
  "${msg:-exit $rc}"

rc=0
as "$secure" - -- pub graspd/v1/depth_frame 0.1 >"$work/no_identity.out" 2>"$work/no_identity.err" || rc=$?
result "no GRASPD_IDENTITY: no participant" \
  "$([ "$rc" = 1 ] && grep -q 'GRASPD_IDENTITY: must name' "$work/no_identity.err" && echo 0 || echo 1)" \
  "$(grep -m1 -o 'GRASPD_IDENTITY: must name the identity' "$work/no_identity.err" || echo "exit $rc")"

if command -v ddsperf >/dev/null; then
  CYCLONEDDS_URI=$secure GRASPD_IDENTITY=ddsperf timeout 20 ddsperf -i "$domain" -D 6 sub \
    >"$work/ddsperf.sub.out" 2>&1 &
  sub_pid=$!
  sleep 0.5
  CYCLONEDDS_URI=$secure GRASPD_IDENTITY=ddsperf timeout 20 ddsperf -i "$domain" -D 4 pub 100Hz size 600k \
    >"$work/ddsperf.pub.out" 2>&1 || true
  wait "$sub_pid" || true
  total=$(sed -n 's/.* total \([0-9]*\) .*/\1/p' "$work/ddsperf.sub.out" | tail -1)
  result "ddsperf pub/sub of 600 KB samples with the ddsperf identity" \
    "$([ "${total:-0}" -gt 0 ] && echo 0 || echo 1)" "received ${total:-none}"
fi

echo "$failures failure(s)"
[ "$failures" = 0 ]
