#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang and runs each for a fixed number of
# executions from its seed corpus, printing executions, coverage and crashes (docs/reliability.md).
#   scripts/fuzz.sh [RUNS] [TARGET...]      RUNS default 1000000; targets default: all
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
runs="${1:-1000000}"
shift || true
build=build-fuzz
cmake -S tests/fuzz -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=()
  for f in tests/fuzz/*_fuzz.cpp; do targets+=("$(basename "$f" .cpp)"); done
fi
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" > /dev/null
printf '| target | executions | coverage (edges) | new corpus units | crashes, hangs, sanitizer reports | seconds |\n|---|---|---|---|---|---|\n'
status=0
for t in "${targets[@]}"; do
  seeds="tests/fuzz/corpus/${t%_fuzz}"
  work="$build/corpus/$t"
  mkdir -p "$work" "$build/crashes/$t"
  cp -n "$seeds"/* "$work"/ 2>/dev/null || true
  log="$build/$t.log"
  start=$(date +%s)
  set +e
  max_len=4096
  [ "$t" = mjcf_fuzz ] && max_len=16384  # the SIA5F's MJCF seed is 10.7 kB
  "$build/$t" -runs="$runs" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/crashes/$t/" "$work" > "$log" 2>&1
  rc=$?
  set -e
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  units=$(grep -o 'new_units_added: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  # libFuzzer also keeps inputs slower than 10 s (slow-unit-*): kept for a look, not failures.
  bad=$(ls "$build/crashes/$t" | grep -vc '^slow-unit-' || true)
  printf '| %s | %s | %s | %s | %s | %s |\n' "$t" "${execs:-0}" "${cov:-0}" "${units:-0}" "$bad" "$secs"
  if [ "$rc" -ne 0 ] || [ "$bad" -ne 0 ]; then
    status=1
    echo "  $t: exit $rc; inputs in $build/crashes/$t, log $log" >&2
  fi
done
echo "# scripts/fuzz.sh $runs; $(clang++ --version | head -1); $(nproc) hardware threads; $(git rev-parse --short HEAD)"
exit $status
