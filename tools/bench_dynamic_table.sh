#!/usr/bin/env bash
# Table I of the paper for orslam (issue 7): ATE (mm: mean ± std and median over seeds of each
# run's ATE RMSE) and RPE (rotation RMSE over 1 s, deg/s) of `orslam slam --dynamic none` vs
# `--dynamic crf+semantic` on the static, dynamic and lowlight presets, base camera, 640x480.
# Sequences are generated afresh with the given seeds (never the shared data) and kept in the work
# folder: a rerun with the same --work only reruns SLAM and the evaluation.
#
# usage: tools/bench_dynamic_table.sh [--orslam build/orslam] [--work DIR] [--seeds "101 102 103 104 105"]
#                                     [--frames 300] [--people N] [--presets "static dynamic lowlight"]
#                                     [--modes "none crf+semantic"]
# Prints a Markdown table; per-run figures are kept in DIR/results.tsv.
set -euo pipefail

orslam=build/orslam
work=$(mktemp -d -t orslam_dynamic_table.XXXXXX)
seeds="101 102 103 104 105"
frames=300
people=""
presets="static dynamic lowlight"
modes="none crf+semantic"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --orslam) orslam=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --people) people=$2; shift 2 ;;
    --presets) presets=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "bench_dynamic_table: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x "$orslam" ]] || { echo "bench_dynamic_table: no orslam binary at $orslam" >&2; exit 2; }
mkdir -p "$work"
results="$work/results.tsv"
printf 'preset\tseed\tmode\tate_mm\trpe_deg_s\n' > "$results"

for preset in $presets; do
  for seed in $seeds; do
    seq_dir="$work/${preset}_${seed}"
    if [[ ! -f "$seq_dir/rig.yaml" ]]; then
      people_arg=()
      [[ -n "$people" && "$preset" == dynamic ]] && people_arg=(--people "$people")
      # Written aside and moved into place, so an interrupted run never leaves a half sequence.
      rm -rf "$seq_dir.partial"
      "$orslam" simulate --preset "$preset" --seed "$seed" --frames "$frames" --width 640 --height 480 \
        "${people_arg[@]}" --out "$seq_dir.partial" --quiet
      rm -rf "$seq_dir"
      mv "$seq_dir.partial" "$seq_dir"
    fi
    gt="$seq_dir/cameras/base/groundtruth.txt"
    for mode in $modes; do
      run_dir="$seq_dir/slam_${mode/+/_}"
      if ! "$orslam" slam --rig "$seq_dir" --camera base --dynamic "$mode" --sequential --quiet \
           --out "$run_dir" > "$run_dir.log" 2>&1; then
        echo "bench_dynamic_table: slam failed on $preset seed $seed ($mode), see $run_dir.log" >&2
        printf '%s\t%s\t%s\tnan\tnan\n' "$preset" "$seed" "$mode" >> "$results"
        continue
      fi
      ate=$("$orslam" eval ate --gt "$gt" --est "$run_dir/trajectory.txt" |
            awk '/absolute_translational_error.rmse/ {printf "%.3f", $2 * 1000}')
      rpe=$("$orslam" eval rpe --gt "$gt" --est "$run_dir/trajectory.txt" --delta 1 --unit s |
            awk '/rotational_error.rmse/ {printf "%.4f", $2}')
      printf '%s\t%s\t%s\t%s\t%s\n' "$preset" "$seed" "$mode" "${ate:-nan}" "${rpe:-nan}" >> "$results"
    done
  done
done

# Mean ± std (sample) and median over the seeds, per preset and mode.
awk -F'\t' -v presets="$presets" -v modes="$modes" '
  NR > 1 && $4 != "nan" { key = $1 SUBSEP $3; n[key]++; ate[key, n[key]] = $4; rpe[key, n[key]] = $5 }
  function stats(arr, key, count,    i, j, s, ss, m, sd, v, t, med) {
    s = 0; for (i = 1; i <= count; i++) { v[i] = arr[key, i]; s += v[i] }
    m = s / count; ss = 0; for (i = 1; i <= count; i++) ss += (v[i] - m) ^ 2
    sd = count > 1 ? sqrt(ss / (count - 1)) : 0
    for (i = 1; i <= count; i++) for (j = i + 1; j <= count; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    med = count % 2 ? v[(count + 1) / 2] : (v[count / 2] + v[count / 2 + 1]) / 2
    return sprintf("%.1f ± %.1f | %.1f", m, sd, med)  # two table cells
  }
  function rstats(arr, key, count,    i, s, ss, m) {
    s = 0; for (i = 1; i <= count; i++) s += arr[key, i]
    m = s / count; ss = 0; for (i = 1; i <= count; i++) ss += (arr[key, i] - m) ^ 2
    return sprintf("%.3f ± %.3f", m, count > 1 ? sqrt(ss / (count - 1)) : 0)
  }
  END {
    np = split(presets, P, " "); nm = split(modes, M, " ")
    print "| preset | --dynamic | runs | ATE mm mean ± std | ATE mm median | RPE deg/s mean ± std |"
    print "|---|---|---|---|---|---|"
    for (p = 1; p <= np; p++) for (q = 1; q <= nm; q++) {
      key = P[p] SUBSEP M[q]
      if (n[key] == 0) { printf "| %s | %s | 0 | failed | failed | failed |\n", P[p], M[q]; continue }
      printf "| %s | %s | %d | %s | %s |\n", P[p], M[q], n[key], stats(ate, key, n[key]), rstats(rpe, key, n[key])
    }
  }' "$results"
echo "per-run figures: $results" >&2
