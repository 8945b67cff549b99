#!/usr/bin/env bash
# Sets up everything and runs graspd's main job: installs the Debian packages, builds, starts the
# daemon (which starts its perception, inference and planner workers) and the Simbody mock robot,
# which renders its camera on a generated tabletop scene, sends each frame to graspd over DDS,
# executes the best grasp in physics and prints grasps and outcomes until the scene is cleared or
# it gives up. Overlays of every frame go to build/demo/. Then it prints the service status.
# GRASPD_DEMO_EXECUTOR=arm: graspd plans the robot's arm and the mock robot's arm executes it.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release

bin=build/release/bin
out=${GRASPD_DEMO_OUT:-build/demo}
domain=${GRASPD_DOMAIN:-42}
objects=${GRASPD_DEMO_OBJECTS:-5}
seed=${GRASPD_DEMO_SEED:-1}
executor=${GRASPD_DEMO_EXECUTOR:-gripper}
mkdir -p "$out"
config=()
retries=()
if [ "$executor" = arm ]; then
  printf 'perception:\n  map: kept\nplanner:\n  arm:\n    enabled: true\n' >"$out/arm.yaml"
  config=(--config "$out/arm.yaml")
  # The robot walks to a new side of the table after each failure (half its grasps are out of the
  # arm's reach from where it stands): it gives up after 5 in a row, not the thesis's 2.
  retries=(--max-failures 5)
fi

# The simulated camera has the thesis's sensor noise; graspd's defaults are for noisy depth.
"$bin/graspd" --domain "$domain" "${config[@]}" 2>"$out/graspd.log" &
daemon=$!
trap 'kill -TERM $daemon 2>/dev/null; wait $daemon 2>/dev/null || true' EXIT
echo "== graspd started (pid $daemon, domain $domain, log $out/graspd.log)"
"$bin/graspctl" status --domain "$domain" --wait 60 >/dev/null || { echo "graspd did not get ready: see $out/graspd.log"; exit 1; }
echo "== graspd is ready"

echo "== graspd-mockrobot: tabletop scene, $objects objects, seed $seed, executed by the $executor"
"$bin/graspd-mockrobot" --domain "$domain" --objects "$objects" --seed "$seed" --overlay-dir "$out" \
  --executor "$executor" "${config[@]}" "${retries[@]}"
echo "== overlays in $out/"

echo
echo "== service status"
"$bin/graspctl" status --domain "$domain"
