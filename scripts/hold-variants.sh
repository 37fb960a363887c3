#!/usr/bin/env bash
# The convergence check of T_c3's verdicts (issue 13 item 3; docs/spinup.md, "Convergence"): the
# holds of a finished study case rerun from the same branch checkpoints with
#   dt2: the time step halved (run.dt_s = the checkpoint's / 2),
#   an2: the analysis interval halved (analysis.interval_s / 2, and output.diagnostics_interval_s with
#        it where longer: the analysis runs at those rows only; before 2026-12-23 it did not, and an2
#        gave the hold's own rows where the diagnostics interval was the analysis interval),
#   long: the hold 1.5 times longer (study hold_s x 1.5),
#   probe: unchanged, at a mark the search did not hold (is creep monotone in the period? the
#          case's first hold job as the template, started at that mark's branch time),
# and each verdict printed beside the study's (holds.csv). A verdict that changes is a T_c3 that
# has not converged in that parameter.
#
#   scripts/hold-variants.sh STUDY_DIR CASE MARK_H [MARK_H ...]
#   e.g. scripts/hold-variants.sh output/studies/table3-small HCP 2.31 2.32
#
# Runs go to STUDY_DIR/CASE/variant-<dt2|an2|long>_T<mark>h (resumable: rerun the same command).
# VARIANTS (default "dt2 an2 long"), THREADS (per run, default 1), JOBS (side by side, default 2),
# RUBBLE (the binary, default build/bin/rubble).
set -euo pipefail
[ $# -ge 3 ] || { sed -n 2,15p "$0"; exit 2; }
dir=$1 case=$2
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
rubble=${RUBBLE:-$root/build/bin/rubble}
mark_dir() { printf '%s/%s/hold_T%.4fh' "$dir" "$case" "$1"; }
branch_of() { printf '%s/%s/spinup/branch_T%.4fh.h5' "$dir" "$case" "$1"; }
variants=${VARIANTS:-dt2 an2 long}
template=$( (ls -d "$dir/$case"/hold_T*h 2>/dev/null || true) | head -1)/job.toml
[ -f "$template" ] || { echo "hold-variants: case $case has no hold job (run its study's T_c3 search first)" >&2; exit 2; }
for m in "$@"; do
  if [ "$variants" != probe ]; then
    [ -f "$(mark_dir "$m")/job.toml" ] || { echo "hold-variants: no hold job $(mark_dir "$m")/job.toml (hold it in the study first, or VARIANTS=probe)" >&2; exit 2; }
  fi
  [ -f "$(branch_of "$m")" ] || { echo "hold-variants: no branch checkpoint $(branch_of "$m")" >&2; exit 2; }
done
key() { "$rubble" config --check "$1" | sed -n "s/^$2 = \([^ ]*\).*/\1/p" | head -1; }
header() { "$rubble" info "$1" | sed -n "s/.*$2 = \([^,]*\).*/\1/p" | head -1; }
run_one() { # variant mark
  local v=$1 m=$2 job out
  job=$(mark_dir "$m")/job.toml
  [ "$v" = probe ] && job=$template
  out=$dir/$case/variant-${v}_T${m}h
  local from end every dt bt extra=()
  from=$(key "$job" hold_from_s)
  end=$(key "$job" t_end_s)
  case $v in
    probe) bt=$(awk -F, -v m="$m" '($1 + 0) == (m + 0) { gsub(/ /, "", $2); print $2 }' "$dir/$case/spinup/branches.csv" | head -1)
           extra=(--set "spin.hold_from_s=$bt" --set "run.t_end_s=$(python3 -c "print($bt + ($end - $from))")") ;;
    dt2) dt=$(header "$(branch_of "$m")" dt_s); extra=(--set "run.dt_s=$(python3 -c "print($dt / 2)")") ;;
    an2) # (the analysis runs at the diagnostics rows only: their interval follows it down)
         every=$(key "$job" interval_s); rows=$(key "$job" diagnostics_interval_s)
         extra=(--set "analysis.interval_s=$(python3 -c "print($every / 2)")"
                --set "output.diagnostics_interval_s=$(python3 -c "print(min($rows, $every / 2))")") ;;
    long) extra=(--set "run.t_end_s=$(python3 -c "print($from + 1.5 * ($end - $from))")") ;;
    *) echo "hold-variants: unknown variant '$v' (accepted: dt2, an2, long, probe)" >&2; return 2 ;;
  esac
  local start=(--restart "$(branch_of "$m")")
  ls "$out"/checkpoint_*.h5 >/dev/null 2>&1 && start=(--resume)
  "$rubble" run "$job" "${start[@]}" --quiet --kokkos-threads="${THREADS:-1}" -o "$out" "${extra[@]}" \
    > "$out.log" 2>&1 || true
}
mkdir -p "$dir/$case"
pids=()
for v in $variants; do
  for m in "$@"; do
    run_one "$v" "$m" &
    pids+=($!)
    if [ ${#pids[@]} -ge "${JOBS:-2}" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
  done
done
wait
echo "case $case: holds rerun from the study's branch checkpoints (dt2: dt / 2, an2: analysis interval / 2, long: hold x 1.5, probe: unchanged at a mark the search did not hold)"
for m in "$@"; do
  branched=$(awk -F, -v c="$case" -v m="$m" '$1 == c && ($2 + 0) == (m + 0) { print $4 }' "$dir/holds.csv" 2>/dev/null | head -1)
  printf '  T = %s h: study: %s\n' "$m" "${branched:-not in holds.csv}"
  for v in $variants; do
    verdict=$(grep -h "creep test over the hold" "$dir/$case/variant-${v}_T${m}h.log" | sed 's/^creep test over the hold //' || true)
    printf '    %-4s %s\n' "$v:" "${verdict:-no verdict (see $dir/$case/variant-${v}_T${m}h.log)}"
  done
done
