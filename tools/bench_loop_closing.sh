#!/usr/bin/env bash
# Loop closing on a synthetic revisit (issue 4): the static preset with the base standing beside
# the table and turning once around and 60 degrees further (`motion: loop`), 640x480, base camera.
# Runs `orslam slam --sequential` with loop closing on and off and prints loops closed and the ATE
# RMSE of each. The sequence is generated once into the work folder (about 5 min for 640 frames on
# 2 cores); a rerun with the same --work only reruns SLAM and the evaluation.
#
# usage: tools/bench_loop_closing.sh [--orslam build/orslam] [--work DIR] [--frames 640]
#                                    [--duration 20] [--seed 5]
set -euo pipefail

orslam=build/orslam
work=$(mktemp -d -t orslam_loop_closing.XXXXXX)
frames=640
duration=20
seed=5
while [[ $# -gt 0 ]]; do
  case "$1" in
    --orslam) orslam=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$work"
seq_dir="$work/loop_${frames}_${duration}_${seed}"
if [[ ! -f "$seq_dir/rig.yaml" ]]; then
  printf 'motion: loop\nloop_duration: %s\n' "$duration" > "$work/sim_loop.yaml"
  "$orslam" simulate --preset static --frames "$frames" --width 640 --height 480 --seed "$seed" \
    --config "$work/sim_loop.yaml" --out "$seq_dir" > "$work/simulate.log"
fi
printf 'loop:\n  enabled: false\n' > "$work/loop_off.yaml"
echo "| loop closing | loops closed | lost | ATE RMSE (mm) |"
echo "|---|---|---|---|"
for mode in on off; do
  out="$work/slam_$mode"
  config=()
  [[ $mode == off ]] && config=(--config "$work/loop_off.yaml")
  "$orslam" slam --rig "$seq_dir" --camera base --out "$out" --sequential "${config[@]}" > "$work/slam_$mode.log" 2>&1
  loops=$(grep -o '"loops_closed": *[0-9]*' "$out/stats.json" | grep -o '[0-9]*$')
  lost=$(grep -o '"lost": *[0-9]*' "$out/stats.json" | grep -o '[0-9]*$')
  ate=$("$orslam" eval ate --gt "$seq_dir/cameras/base/groundtruth.txt" --est "$out/trajectory.txt" --json |
        grep -o '"rmse": *[0-9.e-]*' | head -1 | grep -o '[0-9.e-]*$')
  echo "| $mode | $loops | $lost | $(awk -v a="$ate" 'BEGIN{printf "%.2f", 1000*a}') |"
done
