#!/usr/bin/env bash
# Sets up everything and runs graspd's main job on this machine: installs the Debian packages,
# builds, starts the daemon (which starts its perception, inference and planner workers), renders
# test scenes (a box, a cylinder, a box too wide to grasp) and sends each to the service with
# graspctl, printing the grasps and writing overlay images, then stops the daemon.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release

bin=build/release/bin
out=${GRASPD_DEMO_OUT:-build/demo}
domain=${GRASPD_DOMAIN:-42}
mkdir -p "$out"

"$bin/graspd" --domain "$domain" 2>"$out/graspd.log" &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null; wait $daemon 2>/dev/null || true' EXIT

echo "== graspd started (pid $daemon, domain $domain, log $out/graspd.log)"
for scene in box cylinder wide-box; do
  mkdir -p "$out/$scene"
  "$bin/graspd-testscene" --scene "$scene" --out "$out/$scene" >/dev/null
  echo
  echo "== scene '$scene': graspctl request --depth $out/$scene/depth.png --camera $out/$scene/camera.json"
  "$bin/graspctl" request --domain "$domain" --timeout 30 \
    --depth "$out/$scene/depth.png" --camera "$out/$scene/camera.json" --overlay "$out/$scene/overlay.png"
done
echo
echo "== service status"
"$bin/graspctl" status --domain "$domain"
