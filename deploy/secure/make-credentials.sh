#!/usr/bin/env bash
# Makes a complete set of DDS Security credentials for graspd in DIR (docs/security.md):
#   DIR/ca/        identity CA and permissions CA (certificates and private keys: keep the keys
#                  off the machines that run graspd), the governance document
#   DIR/NAME/      one folder per identity, everything one process needs and nothing else:
#                  identity_ca.pem cert.pem key.pem permissions_ca.pem governance.p7s
#                  permissions.p7s (and the unsigned governance.xml / permissions.xml to read)
# Identities: graspd (the daemon), perception, inference, planner, client (graspctl,
# graspd-bench), mockrobot (graspd-mockrobot). deploy/secure/cyclonedds-secure.xml reads
# $GRASPD_SECURE_DIR/$GRASPD_IDENTITY/*.
#
# Test identities, for checking that the profile refuses what it should:
#   --rogue     "rogue": the client's permissions, but a certificate from another identity CA
#   --outsider  "outsider": a valid certificate, permissions for outsider/* topics only
#   --ddsperf   "ddsperf": a valid certificate, permissions for ddsperf's own DDSPerf* topics only
#               (lets stock ddsperf check a secure deployment's discovery and throughput)
#
# The permissions grants below follow the topics each process reads and writes (names from
# common/include/graspd/common/topics.hpp): a process that opens a topic not in its grant fails
# to start. A new topic in topics.hpp needs a line here.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: make-credentials.sh [--force] [--rogue] [--outsider] [--ddsperf] [--test-identities]
                           [--days N] [--domains MIN-MAX] [--services LIST] [--org NAME] DIR

Makes a test identity CA, a permissions CA, one identity per graspd process, a signed governance
document and one signed permissions document per identity, in DIR.

  --force            DIR already holds credentials: delete them and make new ones
  --rogue            also make "rogue" (certificate from another CA)
  --outsider         also make "outsider" (valid certificate, no graspd topics)
  --ddsperf          also make "ddsperf" (valid certificate, ddsperf's topics only)
  --test-identities  all three of the above
  --days N           validity of certificates and permissions, from now (default 3650)
  --domains MIN-MAX  DDS domain ids the governance and the permissions cover (default 0-230,
                     all that Cyclone's access control accepts; graspd --domain 231/232 cannot
                     be secured)
  --services LIST    graspd service names (graspd --service) the permissions cover, separated
                     by commas: those only (default: the unnamed service only)
  --org NAME         the O= of every subject name (default "graspd test deployment")
EOF
}

force=0 rogue=0 outsider=0 ddsperf=0 days=3650 domains=0-230 services= org="graspd test deployment" dir=
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --rogue) rogue=1 ;;
    --outsider) outsider=1 ;;
    --ddsperf) ddsperf=1 ;;
    --test-identities) rogue=1 outsider=1 ddsperf=1 ;;
    --days) days=${2:?--days needs a value}; shift ;;
    --domains) domains=${2:?--domains needs a value}; shift ;;
    --services) services=${2:?--services needs a value}; shift ;;
    --org) org=${2:?--org needs a value}; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-credentials.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) [ -z "$dir" ] || { echo "make-credentials.sh: one DIR only" >&2; exit 2; }; dir=$1 ;;
  esac
  shift
done
[ -n "$dir" ] || { usage >&2; exit 2; }
case "$days" in ''|0|*[!0-9]*) echo "make-credentials.sh: --days wants a whole number > 0" >&2; exit 2 ;; esac
domain_min=${domains%-*} domain_max=${domains#*-}
case "$domain_min$domain_max" in ''|*[!0-9]*)
  echo "make-credentials.sh: --domains wants MIN-MAX, e.g. 0-230" >&2; exit 2 ;; esac
if [ "$domain_min" -gt "$domain_max" ] || [ "$domain_max" -gt 230 ]; then
  echo "make-credentials.sh: --domains wants MIN <= MAX <= 230 (a larger id makes Cyclone reject the governance)" >&2; exit 2
fi
services=${services//,/ }
for s in $services; do
  case "$s" in *[!A-Za-z0-9._-]*)
    echo "make-credentials.sh: a service name has only letters, digits, '-', '_' and '.' ($s does not)" >&2; exit 2 ;; esac
  [ ${#s} -le 64 ] || { echo "make-credentials.sh: a service name has at most 64 characters ($s)" >&2; exit 2; }
done
case "$org" in *[,/=+\"\\\<\>\;]*)
  echo "make-credentials.sh: --org may not contain , / = + \" \\ < > ;" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "make-credentials.sh: openssl not found" >&2; exit 1; }

identities="graspd perception inference planner client mockrobot"
test_identities=""
[ "$rogue" = 1 ] && test_identities="$test_identities rogue"
[ "$outsider" = 1 ] && test_identities="$test_identities outsider"
[ "$ddsperf" = 1 ] && test_identities="$test_identities ddsperf"
every_name="$identities rogue outsider ddsperf"

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)  # absolute: the Cyclone profile and the printed exports need it
existing=""
for name in ca rogue-ca $every_name; do
  [ -e "$dir/$name" ] && existing="$existing $name"
done
if [ -n "$existing" ]; then
  if [ "$force" != 1 ]; then
    echo "make-credentials.sh: $dir already holds credentials ($existing ); --force replaces them" >&2
    exit 1
  fi
  for name in $existing; do rm -rf "${dir:?}/$name"; done
fi

umask 077  # private keys readable by their owner only
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Dates: certificates start now (openssl), permissions one hour back so that a grant made on this
# host is already valid on a host whose clock is a little behind.
not_before=$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%SZ)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%SZ)

new_key() {  # FILE: a P-256 key (Cyclone accepts RSA-2048 or P-256; P-256 makes handshakes faster)
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null
}

new_ca() {  # FOLDER BASENAME CN KEY_USAGE
  new_key "$1/$2.key"
  openssl req -x509 -new -key "$1/$2.key" -out "$1/$2.pem" -days "$days" -sha256 \
    -subj "/O=$org/CN=$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,$4"
}

new_identity() {  # NAME CA_FOLDER: DIR/NAME/{key,cert}.pem, cert signed by CA_FOLDER/identity_ca
  local name=$1 ca=$2 out=$dir/$1
  mkdir -p "$out"
  new_key "$out/key.pem"
  openssl req -new -key "$out/key.pem" -out "$work/$name.csr" -subj "/O=$org/CN=$name"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' \
    >"$work/$name.ext"
  openssl x509 -req -in "$work/$name.csr" -CA "$ca/identity_ca.pem" -CAkey "$ca/identity_ca.key" \
    -set_serial "0x$(openssl rand -hex 16)" -days "$days" -sha256 -extfile "$work/$name.ext" \
    -out "$out/cert.pem" 2>/dev/null
  cp "$ca/identity_ca.pem" "$out/identity_ca.pem"
  cp "$dir/ca/permissions_ca.pem" "$out/permissions_ca.pem"
  cp "$dir/ca/governance.p7s" "$out/governance.p7s"
  cp "$dir/ca/governance.xml" "$out/governance.xml"
  chmod 644 "$out"/*.pem "$out"/*.p7s "$out"/*.xml
  chmod 600 "$out/key.pem"
  chmod 755 "$out"
}

sign() {  # IN.xml OUT.p7s: S/MIME signed by the permissions CA, its certificate included
  openssl smime -sign -in "$1" -text -out "$2" \
    -signer "$dir/ca/permissions_ca.pem" -inkey "$dir/ca/permissions_ca.key"
}

topics_xml() {  # "T1 T2 ...": one <topic> each (read -a splits without expanding the wildcards)
  local t list
  read -ra list <<<"$1"
  for t in "${list[@]}"; do printf '            <topic>%s</topic>\n' "$t"; done
}

# Each role: the topics its process writes (publish) and reads (subscribe). Topic creation is
# allowed where a topic is in either list.
v=graspd/v1 v2=graspd/v2 v3=graspd/v3 i=graspd/v1/internal s=graspd/v1/sim
# Clients all use graspd's client library, which opens every public topic it may use.
client_pub="$v/depth_frame $v/joint_state $v2/map_request"
# graspd's client library reads the v3 results; a client built from the v2 or v1 IDL reads those
# (v1 with arm_plans).
client_sub="$v3/grasp_result $v2/grasp_result $v2/map_reply $v/grasp_result $v/service_status $v/ros2_status $v/delivery_status $v/workers $v/arm_plans"
worker_pub="$i/stage_event $i/worker_result $i/heartbeat"  # every worker's link to the daemon
# ROS 2 (only with ros2.enabled): rmw_cyclonedds puts /x on the DDS topic rt/x. The daemon reads
# the camera, TF and joint states (topic names are configurable: rt/*) and writes rt/graspd/*;
# graspd-bench --ros2 plays the camera. The client's list is for the default topic names.
ros_client_pub="rt/camera/* rt/tf rt/tf_static rt/joint_states"

role_pub() {
  case "$1" in
    graspd) echo "$v3/grasp_result $v2/grasp_result $v2/map_reply $v/grasp_result $v/service_status $v/delivery_status $v/workers $v/arm_plans $v/ros2_status" \
                 "$i/frame $i/joint_state $i/map_request rt/graspd/*" ;;
    perception) echo "$i/prepared_frame/* $i/collision_map $worker_pub" ;;  # one topic per inference worker
    inference) echo "$i/candidates $worker_pub" ;;
    planner) echo "$i/map_reply $worker_pub" ;;
    client|rogue) echo "$client_pub $s/scene_command $s/execute_grasp $ros_client_pub" ;;
    mockrobot) echo "$client_pub $s/scene_state $s/execution_result" ;;
    outsider) echo "outsider/*" ;;
    ddsperf) echo "DDSPerf*" ;;
  esac
}
role_sub() {
  case "$1" in
    graspd) echo "$v/depth_frame $v/joint_state $v/workers $v2/map_request $i/worker_result $i/stage_event" \
                 "$i/heartbeat $i/map_reply rt/*" ;;
    perception) echo "$i/frame" ;;
    inference) echo "$i/prepared_frame/*" ;;
    planner) echo "$i/collision_map $i/candidates $i/joint_state $i/map_request" ;;
    client|rogue) echo "$client_sub $s/scene_state $s/execution_result rt/graspd/*" ;;
    mockrobot) echo "$client_sub $s/scene_command $s/execute_grasp" ;;
    outsider) echo "outsider/*" ;;
    ddsperf) echo "DDSPerf*" ;;
  esac
}

# A graspd service is a DDS partition (its name; the unnamed service is the default partition,
# which a rule without <partitions> covers). One of ddsperf's readers uses another partition.
partitions_xml() {
  local s
  if [ "$1" = ddsperf ]; then
    printf '\n          <partitions><partition>*</partition></partitions>'
  elif [ -n "$services" ]; then
    printf '\n          <partitions>'
    for s in $services; do printf '<partition>%s</partition>' "$s"; done
    printf '</partitions>'
  fi
}

# <publish> or <subscribe> rules for NAME's TOPICS: graspd's own in the service partitions, and
# ROS 2's (rt/...) in the default partition, which ROS 2 nodes use whatever graspd's service.
rules_xml() {  # publish|subscribe NAME "T1 T2 ..."
  local kind=$1 name=$2 t list own=() ros=()
  read -ra list <<<"$3"
  for t in "${list[@]}"; do
    case "$t" in rt/*) ros+=("$t") ;; *) own+=("$t") ;; esac
  done
  if [ ${#own[@]} -gt 0 ]; then
    printf '        <%s>\n          <topics>\n%s\n          </topics>%s\n        </%s>\n' \
      "$kind" "$(topics_xml "${own[*]}")" "$(partitions_xml "$name")" "$kind"
  fi
  if [ ${#ros[@]} -gt 0 ]; then
    printf '        <%s>\n          <topics>\n%s\n          </topics>\n        </%s>\n' \
      "$kind" "$(topics_xml "${ros[*]}")" "$kind"
  fi
}

write_permissions() {  # NAME: DIR/NAME/permissions.{xml,p7s}, one grant for NAME's certificate
  local name=$1 out=$dir/$1 subject
  subject=$(openssl x509 -in "$out/cert.pem" -noout -subject -nameopt RFC2253)
  subject=${subject#subject=}
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- graspd DDS Security permissions for "$name" (deploy/secure/make-credentials.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="graspd_$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
        </domains>
$(rules_xml publish "$name" "$(role_pub "$name")")
$(rules_xml subscribe "$name" "$(role_sub "$name")")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$out/permissions.xml"
  sign "$out/permissions.xml" "$out/permissions.p7s"
  chmod 644 "$out/permissions.xml" "$out/permissions.p7s"
}

write_governance() {  # DIR/ca/governance.{xml,p7s}
  local pattern
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- graspd DDS Security governance (deploy/secure/make-credentials.sh): only authenticated
     participants with a grant for the domain may join; discovery, liveliness and every RTPS
     message are encrypted; every topic is access controlled and its payload encrypted. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
EOF
    # graspd's own topics, ROS 2 topics, and everything else: all alike. The last rule keeps any
    # other topic access controlled too (a topic that no rule matches cannot be created at all).
    for pattern in 'graspd/v1/*' 'rt/*' '*'; do
      cat <<EOF
        <topic_rule>
          <topic_expression>$pattern</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
    done
    cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } >"$dir/ca/governance.xml"
  sign "$dir/ca/governance.xml" "$dir/ca/governance.p7s"
}

mkdir -p "$dir/ca"
new_ca "$dir/ca" identity_ca "graspd identity CA" keyCertSign,cRLSign
# The permissions CA signs the documents itself (S/MIME): it needs digitalSignature.
new_ca "$dir/ca" permissions_ca "graspd permissions CA" digitalSignature,keyCertSign,cRLSign
write_governance
chmod 644 "$dir/ca"/*.pem "$dir/ca"/*.xml "$dir/ca"/*.p7s

for name in $identities $test_identities; do
  if [ "$name" = rogue ]; then
    # Another CA that graspd does not trust; the rogue trusts it for its own certificate.
    mkdir -p "$dir/rogue-ca"
    new_ca "$dir/rogue-ca" identity_ca "rogue identity CA" keyCertSign,cRLSign
    new_identity rogue "$dir/rogue-ca"
  else
    new_identity "$name" "$dir/ca"
  fi
  write_permissions "$name"
done

echo "made in $dir:"
echo "  ca/identity_ca.pem, ca/permissions_ca.pem (+ .key: keep them off the graspd machines)"
echo "  ca/governance.xml, ca/governance.p7s (domains $domain_min-$domain_max)"
[ "$rogue" = 1 ] && echo "  rogue-ca/identity_ca.pem (+ .key): the CA of the rogue identity"
for name in $identities $test_identities; do
  enddate=$(openssl x509 -in "$dir/$name/cert.pem" -noout -enddate)
  printf '  %-11s %s, valid until %s\n' "$name/" \
    "$(openssl x509 -in "$dir/$name/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')" \
    "${enddate#notAfter=}"
done
echo "permissions valid $not_before to $not_after"
echo "use: export GRASPD_SECURE_DIR=$dir GRASPD_IDENTITY=client"
echo "     export CYCLONEDDS_URI=file://$(cd "$(dirname "$0")" && pwd)/cyclonedds-secure.xml"
