#!/usr/bin/env bash
# Renders docs/sensors/<setup>.png: for each shipped setup, a simulated recording of that setup
# (simulate), `roslaunch pointwise_lio <setup>.launch` with the recording's pointwise_lio.yaml,
# `rosbag play --clock`, rviz under Xvfb; then the saved trajectory against the ground truth
# (scripts/evaluate). Needs a built workspace:
#   PWLIO_WS=/path/to/ws docs/sensors/make_screenshots.sh [setup ...]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/scripts/common.sh"
pwlio_source_ws
out="$root/docs/sensors"
work="$(mktemp -d /tmp/pwlio_shots_XXXXXX)"
declare -A SIM=(
  [spot_vlp16_vectornav]="--scene campus --trajectory legged --lidar velodyne_vlp16 --no-time-field"
  [velodyne_vlp16]="--scene campus --trajectory handheld --lidar velodyne_vlp16"
  [ouster_os1]="--scene campus --trajectory handheld --lidar ouster_os1_64"
  [livox_avia]="--scene warehouse --trajectory handheld --lidar livox_avia --livox-custom-msg --accel-in-g"
  [livox_mid360]="--scene warehouse --trajectory handheld --lidar livox_mid360 --livox-custom-msg --accel-in-g"
)
setups=("$@")
[ ${#setups[@]} -gt 0 ] || setups=(spot_vlp16_vectornav velodyne_vlp16 ouster_os1 livox_avia livox_mid360)
for setup in "${setups[@]}"; do
  rec="$work/$setup"
  # shellcheck disable=SC2086
  "$(pwlio_bin simulate)" ${SIM[$setup]} --duration 12 --seed 1 --output "$rec" > /dev/null
  cat > "$work/run.sh" <<RUN
#!/usr/bin/env bash
roslaunch pointwise_lio $setup.launch extra_params:=$rec/pointwise_lio.yaml use_sim_time:=true \
  rviz:=true output_dir:=$rec/out > $rec/launch.log 2>&1 &
sleep 12
rosbag play --clock -q $rec/data.bag > /dev/null
sleep 3
import -window root $out/$setup.png
kill -INT \$(pgrep -f "roslaunch pointwise_lio $setup.launch")
sleep 6
RUN
  chmod +x "$work/run.sh"
  timeout 180 xvfb-run -a -s "-screen 0 1280x800x24" "$work/run.sh"
  echo "== $setup: $(grep -h "\[pointwise_lio\] on shutdown" "$rec/launch.log" | tr "\n" " ")"
  /usr/bin/python3 "$root/scripts/evaluate" --ground-truth "$rec/ground_truth.tum" \
    --estimate "$rec/out/trajectory.tum" | grep -E "ATE rmse|final drift|path length" || true
done
rm -rf "$work"
