#!/usr/bin/env bash
# End-to-end benchmarks of the ground-state search: the sweep kernel's trial-move rate,
# cost growth with cells, and whole `fast` / `thorough` searches on the pillar mold, with wall
# time and peak memory. Prints medians; docs/annealing.md records the numbers and the machine.
#
#   scripts/bench_anneal.sh [BUILD_DIR] [what...]   what: kernel speedup scaling relax fast60k
#                                                         thorough60k fast1M quality15k run60k
#                                                         (default: all)
# speedup: the kernel against the plain scalar sweep (BM_SweepSpeedup), on every instruction set
# this CPU runs.
# relax: the relaxer's gradient and 100 FIRE steps at 60k and 1M cells (bench_energy).
# CONDOR_BENCH_STAGES=1 (or =all) makes the whole-search benchmarks print their stages with times.
# run60k is the README's main command (condor run on the STL pillar design, outputs included),
# three times, with the energy of each.
# Other engineers share the cores: the load average is printed with every number.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build/anneal}"
shift || true
what=("$@")
[[ ${#what[@]} -eq 0 ]] && what=(kernel speedup scaling relax fast60k thorough60k fast1M quality15k run60k)
bench="$build/tests/benchmarks/bench_sweep"
bench_energy="$build/tests/benchmarks/bench_energy"
if [[ ! -x "$bench" || ! -x "$bench_energy" ]]; then
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target bench_sweep bench_energy
fi

machine() {
  echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores," \
       "$(awk '/MemTotal/ {printf "%.1f GiB", $2/1048576}' /proc/meminfo)"
}
load() { cut -d' ' -f1-3 /proc/loadavg; }

# One benchmark process; prints its result lines, wall time and peak RSS.
run_one() {
  local program="$bench"
  if [[ "$1" == --energy ]]; then program="$bench_energy"; shift; fi
  local filter="$1"; shift
  local tmp; tmp="$(mktemp)"
  echo "== $filter (load before: $(load))"
  /usr/bin/time -f "wall %e s, peak RSS %M KiB" -o "$tmp" \
    "$program" --benchmark_filter="$filter" "$@" 2>&1 | grep -E "^BM_|_median|_mean|^ +[0-9.]+ s " || true
  cat "$tmp"; rm -f "$tmp"
  echo "   (load after: $(load))"
}

machine
for w in "${what[@]}"; do
  case "$w" in
    kernel)   run_one 'BM_Sweep/pillar60k' --benchmark_repetitions=5 --benchmark_report_aggregates_only=true ;;
    speedup)
      isas=(baseline)
      grep -qw avx2 /proc/cpuinfo && isas=(avx2 "${isas[@]}")
      grep -qw avx512f /proc/cpuinfo && isas=(avx512 "${isas[@]}")
      for isa in "${isas[@]}"; do
        echo "-- CONDOR_SWEEP_ISA=$isa"
        CONDOR_SWEEP_ISA="$isa" run_one 'BM_SweepSpeedup' --benchmark_repetitions=3 \
          --benchmark_report_aggregates_only=true --benchmark_counters_tabular=true
      done ;;
    scaling)  run_one 'BM_Sweep/cells(10k|100k|1M)' --benchmark_repetitions=3 --benchmark_report_aggregates_only=true ;;
    relax)    run_one --energy 'BM_FastGradient|BM_RelaxSteps' --benchmark_repetitions=3 --benchmark_report_aggregates_only=true ;;
    fast60k)  for seed in 1 2 3; do run_one "BM_GroundState/fast_pillar60k" ; done ;;
    thorough60k) run_one 'BM_GroundState/thorough_pillar60k' ;;
    fast1M)   run_one 'BM_GroundState/fast_cells1M' ;;
    quality15k) run_one 'BM_GroundState/(fast|thorough)_pillar15k' ;;
    run60k)
      condor="$build/condor"
      [[ -x "$condor" ]] || cmake --build "$build" -j2 --target condor
      for i in 1 2 3; do
        out="$(mktemp -d)"
        echo "== condor run share/designs/pillar/pillar.toml (load before: $(load))"
        /usr/bin/time -f "wall %e s, user %U s, peak RSS %M KiB" \
          "$condor" run "$here/share/designs/pillar/pillar.toml" --out "$out" 2>&1 | tail -1
        grep -E '"(energy|cells_outside)"' "$out/summary.json" | tr -d ' \n'; echo
        rm -rf "$out"
      done ;;
    *) echo "unknown benchmark group: $w" >&2; exit 2 ;;
  esac
done
