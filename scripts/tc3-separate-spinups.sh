#!/usr/bin/env bash
# The paper's T_c3 procedure (Sec. 3.3), to check the branched holds of `rubble study` against it:
# one separate spin-up per candidate T_final (the same path with its T_final changed: same t_start,
# T_inter, t_final and rests, so the slow phase is slower the longer T_final), then held at T_final
# for the study's hold length; the creep test of each hold is printed beside the study's verdict.
#
#   scripts/tc3-separate-spinups.sh STUDY_DIR CASE HOLD_S MARK_H [MARK_H ...]
#   e.g. scripts/tc3-separate-spinups.sh output/studies/convergence-small HCP 40000 2.54 2.55
#
# Each run goes to STUDY_DIR/CASE/separate_T<mark>h (resumable: rerun the same command). Set
# THREADS (default 1) and JOBS (runs side by side, default 2).
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,12p "$0"; exit 2; }
dir=$1 case=$2 hold=$3
shift 3
root=$(cd "$(dirname "$0")/.." && pwd)
rubble=${RUBBLE:-$root/build/bin/rubble}
job=$dir/$case/spinup/job.toml
[ -f "$job" ] || { echo "tc3-separate-spinups: no spin-up job file $job (run the study first)" >&2; exit 2; }
get() { "$rubble" config --check "$job" | sed -n "s/^$1 = \([^ ]*\).*/\1/p" | head -1; }
t_start=$(get time_start_s) t_inter=$(get time_inter_s) t_final=$(get time_final_s)
t_end_path=$(python3 -c "print($t_start + $t_inter + $t_final)")
t_end=$(python3 -c "print($t_end_path + $hold)")
run_one() {
  local mark=$1 out=$dir/$case/separate_T${1}h
  "$rubble" run "$job" --resume --quiet --kokkos-threads="${THREADS:-1}" -o "$out" \
    --set spin.period_final_h="$mark" --set spin.branch_period_max_h=0 \
    --set spin.hold_from_s="$t_end_path" --set run.t_end_s="$t_end" > "$out.log" 2>&1 || true
}
mkdir -p "$dir/$case"
pids=()
for m in "$@"; do
  run_one "$m" &
  pids+=($!)
  if [ ${#pids[@]} -ge "${JOBS:-2}" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait
echo "case $case: separate spin-ups along the path with T_final changed, each held $hold s (paper Sec. 3.3)"
for m in "$@"; do
  verdict=$(grep -h "creep test over the hold" "$dir/$case/separate_T${m}h.log" | sed 's/^creep test over the hold //' || true)
  branched=$(awk -F, -v c="$case" -v m="$m" '$1 == c && ($2 + 0) == (m + 0) { print $4 }' "$dir/holds.csv" 2>/dev/null | head -1)
  printf '  T_final = %s h: separate spin-up + hold: %s | branched hold (holds.csv): %s\n' "$m" \
    "${verdict:-no verdict (see $dir/$case/separate_T${m}h.log)}" "${branched:-not held}"
done
