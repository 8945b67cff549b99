#!/usr/bin/env bash
# Separate network stacks on one machine, to run graspd's processes as if on separate hosts
# (docs/deploy.md "Proof with separate network stacks"): network namespaces joined by a bridge,
# each with one veth interface named eth0, and a Cyclone profile per namespace made from a shipped
# one (deploy/cyclonedds-unicast.xml: its peers become the namespaces' addresses;
# deploy/cyclonedds-multicast.xml as it is).
#
#   scripts/netns-lab.sh up NAME COUNT PROFILE OUTDIR   namespaces NAME-0 .. NAME-<COUNT-1>,
#                                                      10.<subnet>.0.1 .. ; OUTDIR/NAME-<i>.xml
#   scripts/netns-lab.sh down NAME                     removes them (and the bridge)
#
# Then: ip netns exec NAME-0 env CYCLONEDDS_URI=file://OUTDIR/NAME-0.xml graspd --domain 7 ...
# Needs root and iproute2. Exits 3 (and says why) where namespaces cannot be made here, so that a
# test can skip with that message. NAME: at most 8 letters or digits (interface names are short).
set -euo pipefail

die() { echo "netns-lab: $*" >&2; exit 1; }
cannot() { echo "netns-lab: cannot make network namespaces here: $*" >&2; exit 3; }

command=${1:-}
name=${2:-}
[[ $name =~ ^[a-z0-9]{1,8}$ ]] || die "usage: $0 up NAME COUNT PROFILE OUTDIR | down NAME (NAME: 1-8 of a-z0-9)"
bridge=$name-br

down() {
  local ns
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E "^$name-[0-9]+$" || true); do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
  ip link del "$bridge" 2>/dev/null || true
}

case "$command" in
  down)
    down
    ;;
  up)
    count=${3:?count}
    profile=${4:?profile}
    out=${5:?outdir}
    [ -r "$profile" ] || die "no profile $profile"
    [ "$(id -u)" -eq 0 ] || cannot "not root"
    command -v ip > /dev/null || cannot "no 'ip' (Debian package iproute2)"
    down
    # A /16 of its own per NAME (a test and a benchmark may run side by side).
    subnet=$((200 + $(printf '%s' "$name" | cksum | cut -d' ' -f1) % 50))
    ip link add "$bridge" type bridge 2> /dev/null || cannot "ip link add type bridge failed"
    ip link set "$bridge" up
    peers=()
    for ((i = 0; i < count; i++)); do peers+=("10.$subnet.0.$((i + 1))"); done
    mkdir -p "$out"
    for ((i = 0; i < count; i++)); do
      ns=$name-$i
      ip netns add "$ns" 2> /dev/null || { down; cannot "ip netns add failed"; }
      ip link add "$name-v$i" type veth peer name eth0 netns "$ns" 2> /dev/null || { down; cannot "no veth"; }
      ip link set "$name-v$i" master "$bridge" up
      ip -n "$ns" link set lo up
      ip -n "$ns" addr add "${peers[$i]}/16" dev eth0
      ip -n "$ns" link set eth0 up
      # The profile for this namespace: its peers are every namespace's address.
      peer_xml=""
      for p in "${peers[@]}"; do peer_xml+="<Peer address=\"$p\"/>"; done
      python3 - "$profile" "$out/$ns.xml" "$peer_xml" <<'EOF'
import re, sys
xml = open(sys.argv[1]).read()
if "<Peers>" in xml:
    xml = re.sub(r"<Peers>.*?</Peers>", "<Peers>" + sys.argv[3] + "</Peers>", xml, flags=re.S)
open(sys.argv[2], "w").write(xml)
EOF
      echo "$ns ${peers[$i]} $out/$ns.xml"
    done
    ;;
  *)
    die "usage: $0 up NAME COUNT PROFILE OUTDIR | down NAME"
    ;;
esac
