#!/usr/bin/env bash
# The graspd .deb, installed on this machine and used the way a robot team would:
#   builds it from the release build (cpack), installs it with apt, starts the service as
#   graspd.service does (systemctl where systemd runs, else the unit's ExecStart as the graspd user),
#   with its inference worker left out (--workers) and started from graspd-worker@.service instead,
#   as on an inference server; sends a request from another user (nobody) with the installed
#   graspctl, then removes the package and checks that nothing of graspd still runs and its
#   programs are gone.
# Needs root (or sudo) and the release build. Leaves an existing graspd installation alone: it then
# says so and stops. GRASPD_PACKAGE_DOMAIN (default 174) is the DDS domain of the test.
set -euo pipefail
cd "$(dirname "$0")/.."

sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
domain=${GRASPD_PACKAGE_DOMAIN:-174}
build=build/release

if dpkg-query -W -f='${Status}' graspd 2>/dev/null | grep -q "install ok installed"; then
  echo "test-package: graspd is already installed on this machine; not replacing it (skipped)"
  exit 0
fi

echo "test-package: building the .deb"
(cd "$build" && cpack -G DEB > cpack.log 2>&1) || { cat "$build/cpack.log"; exit 1; }
deb=$(ls -t "$build"/graspd_*.deb | head -1)
echo "test-package: $deb ($(du -h "$deb" | cut -f1)); depends: $(dpkg-deb -f "$deb" Depends | cut -c1-200)..."

work=$(mktemp -d)
started=""
cleanup() {
  [ -n "$started" ] && "${sudo[@]}" pkill -TERM -u graspd -f '^/usr/bin/graspd' 2>/dev/null || true
  if dpkg-query -W -f='${Status}' graspd 2>/dev/null | grep -q "install ok installed"; then
    "${sudo[@]}" apt-get remove -y -qq graspd > /dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

echo "test-package: apt-get install $deb"
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "./$deb" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log"; exit 1; }
getent passwd graspd > /dev/null || { echo "test-package: FAILED: no graspd user"; exit 1; }
for f in /usr/bin/graspd /usr/bin/graspd-inference /usr/bin/graspctl /usr/share/graspd/models/gpnet.onnx \
         /usr/share/graspd/models/gpnet_far.onnx \
         /etc/graspd/graspd.yaml /etc/graspd/cyclonedds.xml /etc/default/graspd \
         /usr/lib/systemd/system/graspd.service /usr/lib/systemd/system/graspd-worker@.service \
         /usr/share/graspd/deploy/cyclonedds-unicast.xml /usr/share/graspd/deploy/cyclonedds-multicast.xml; do
  [ -e "$f" ] || { echo "test-package: FAILED: the package did not install $f"; exit 1; }
done
dpkg-query --control-show graspd conffiles | grep -q /etc/graspd/graspd.yaml \
  || { echo "test-package: FAILED: /etc/graspd/graspd.yaml is not a conffile"; exit 1; }

unit=/usr/lib/systemd/system/graspd.service
worker_unit=/usr/lib/systemd/system/graspd-worker@.service
if command -v systemd-analyze > /dev/null; then
  # Every key known to this systemd, every command there: verify prints nothing.
  out=$(systemd-analyze verify "$unit" /usr/lib/systemd/system/graspd-mockrobot.service \
        /usr/lib/systemd/system/graspd-worker@inference.service 2>&1 || true)
  [ -z "$out" ] || { echo "test-package: FAILED: systemd-analyze verify:"; echo "$out"; exit 1; }
  echo "test-package: systemd-analyze verify: the three units clean"
fi
graspd_args="--domain=$domain --workers=perception,planner"
worker_args="--domain=$domain"
if [ -d /run/systemd/system ]; then
  echo "test-package: systemctl start graspd (GRASPD_ARGS=$graspd_args) and graspd-worker@inference"
  "${sudo[@]}" mkdir -p /run/systemd/system/graspd.service.d /run/systemd/system/graspd-worker@inference.service.d
  printf '[Service]\nEnvironment="GRASPD_ARGS=%s"\nEnvironmentFile=\n' "$graspd_args" |
    "${sudo[@]}" tee /run/systemd/system/graspd.service.d/test.conf > /dev/null
  printf '[Service]\nEnvironment="GRASPD_WORKER_ARGS=%s"\nEnvironmentFile=\n' "$worker_args" |
    "${sudo[@]}" tee /run/systemd/system/graspd-worker@inference.service.d/test.conf > /dev/null
  "${sudo[@]}" systemctl daemon-reload
  "${sudo[@]}" systemctl restart graspd.service graspd-worker@inference.service
  started=systemd
else
  # No systemd (a container): the units' own ExecStart and Environment, as their User.
  exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
  uri=$(sed -n 's/^Environment=CYCLONEDDS_URI=//p' "$unit")
  command=${exec_start//\$GRASPD_ARGS/$graspd_args}
  echo "test-package: no systemd; as graspd: CYCLONEDDS_URI=$uri $command"
  # shellcheck disable=SC2086  # the unit's command line, split into words as systemd does
  "${sudo[@]}" runuser -u graspd -- env CYCLONEDDS_URI="$uri" $command > "$work/graspd.log" 2>&1 &
  worker_start=$(sed -n 's/^ExecStart=//p' "$worker_unit")
  worker_start=${worker_start//%i/inference}
  worker_command=${worker_start//\$GRASPD_WORKER_ARGS/$worker_args}
  echo "test-package: as graspd: GRASPD_IDENTITY=inference $worker_command"
  # shellcheck disable=SC2086
  "${sudo[@]}" runuser -u graspd -- env CYCLONEDDS_URI="$uri" GRASPD_IDENTITY=inference $worker_command \
    > "$work/worker.log" 2>&1 &
  started=hand
fi

chmod 755 "$work"
/usr/bin/graspd-testscene --scene box --out "$work/frame" > /dev/null
chmod -R a+rX "$work/frame"
echo "test-package: graspctl request as nobody"
if ! "${sudo[@]}" runuser -u nobody -- /usr/bin/graspctl request --domain "$domain" --timeout 120 \
      --depth "$work/frame/depth.png" --camera "$work/frame/camera.json" --json > "$work/result.json"; then
  echo "test-package: FAILED: the request was not served"; cat "$work/result.json"
  [ -f "$work/graspd.log" ] && tail -30 "$work/graspd.log"
  [ -f "$work/worker.log" ] && tail -30 "$work/worker.log"
  exit 1
fi
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['status']=='ok', r; \
print('test-package: served,', len(r['grasps']), 'grasps')" "$work/result.json"
/usr/bin/graspctl status --domain "$domain" --json > "$work/status.json"
python3 -c "import json,sys; w={x['name']: x for x in json.load(open(sys.argv[1]))['workers']}; \
assert w['inference']['origin']=='remote' and w['perception']['origin']=='local', w; \
print('test-package: the inference worker of graspd-worker@.service joined from', w['inference']['host'])" \
  "$work/status.json"

echo "test-package: apt-get remove graspd"
[ "$started" = systemd ] && "${sudo[@]}" rm -rf /run/systemd/system/graspd.service.d \
  /run/systemd/system/graspd-worker@inference.service.d
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq graspd > "$work/remove.log" 2>&1 \
  || { cat "$work/remove.log"; exit 1; }
started=""
if pgrep -u graspd -f '^/usr/bin/graspd' > /dev/null; then
  echo "test-package: FAILED: graspd processes still run after apt-get remove:"; pgrep -a -u graspd; exit 1
fi
[ ! -e /usr/bin/graspd ] || { echo "test-package: FAILED: /usr/bin/graspd is still there"; exit 1; }
echo "test-package: passed (installed, served a request from another user, removed, nothing left running)"
