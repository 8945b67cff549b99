#!/usr/bin/env bash
# A pool of inference workers, each in a network namespace of its own (docs/deploy.md, "A pool of
# inference workers"): for each pool size N, graspd (perception and planner, --workers) in one
# namespace, N inference workers in N more, and the load in the last one:
# `graspd-bench soak --clients C` (closed-loop streams) for the given seconds. Prints what the soak
# prints for each size: frames served per second, latency, errors.
#
#   scripts/pool-netns.sh [SIZES] [SECONDS] [CLIENTS]      defaults: "1 2 3" 60 3
#
# Needs root, iproute2 and the release build. Domain 182. Profile: deploy/cyclonedds-unicast.xml.
set -euo pipefail
cd "$(dirname "$0")/.."

sizes=${1:-"1 2 3"}
seconds=${2:-60}
clients=${3:-3}
bin=build/release/bin
lab=gppool
domain=182
out=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  sleep 1
  scripts/netns-lab.sh down "$lab"
  rm -rf "$out"
}
trap cleanup EXIT

in_ns() {  # NAMESPACE-INDEX PROGRAM ARGS...: runs it in the background in that namespace
  local i=$1
  shift
  ip netns exec "$lab-$i" env CYCLONEDDS_URI="file://$out/$lab-$i.xml" "$@" &
  pids+=($!)
}

minutes=$(python3 -c "print($seconds / 60)")
for n in $sizes; do
  count=$((n + 2))
  scripts/netns-lab.sh up "$lab" "$count" deploy/cyclonedds-unicast.xml "$out" > /dev/null
  pids=()
  in_ns 0 "$bin/graspd" --domain "$domain" --workers perception,planner --log-level warn
  for ((i = 1; i <= n; i++)); do in_ns "$i" "$bin/graspd-inference" --domain "$domain" --log-level warn; done
  client=$((n + 1))
  run_client() { ip netns exec "$lab-$client" env CYCLONEDDS_URI="file://$out/$lab-$client.xml" "$@"; }
  waited=0
  until run_client "$bin/graspctl" status --domain "$domain" --json 2> /dev/null |
      python3 -c "import json,sys; s=json.load(sys.stdin); \
sys.exit(0 if s['ready'] and sum(w['name']=='inference' and w['state']=='running' for w in s['workers'])==$n else 1)"; do
    waited=$((waited + 1))
    [ $waited -lt 120 ] || { echo "pool-netns: graspd with $n inference workers was not ready in 120 s" >&2; exit 1; }
    sleep 1
  done
  echo "pool-netns: $n inference workers, each in its own namespace; $clients closed-loop clients for $seconds s"
  run_client "$bin/graspd-bench" soak --domain "$domain" --clients "$clients" --minutes "$minutes" --warmup 0 \
    --out "$out/soak-$n" 2>&1 | grep -E "^soak:|served frames|errors" || true
  run_client "$bin/graspctl" status --domain "$domain" | grep -E "inference" || true
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  scripts/netns-lab.sh down "$lab"
done
