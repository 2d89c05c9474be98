#!/usr/bin/env bash
# The short regression batch of CI (ctest RegressionBatch.AgainstCommittedBaseline): the jobs of
# bench/ci_jobs.yaml through `restock batch run`, then `restock regress` against the committed
# bench/baselines/ci.json (exit 1 on a significant regression) and `restock report`.
#   bench/ci_regression.sh RESTOCK OUT            run and compare
#   bench/ci_regression.sh RESTOCK OUT --update   run and rewrite the baseline (commit it with a reason)
set -euo pipefail
restock="${1:?path to the restock binary}"
out="${2:?batch folder}"
mode="${3:-}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
baseline="$repo/bench/baselines/ci.json"
rm -rf "$out"
"$restock" batch run --jobs-file "$repo/bench/ci_jobs.yaml" --workers 2 --timeout-s 600 --progress-interval-s 30 --out "$out"
"$restock" batch status "$out"
if [ "$mode" = --update ]; then
  "$restock" regress --update --baseline "$baseline" "$out"
  exit 0
fi
"$restock" report "$out" --baseline "$baseline"
"$restock" regress --baseline "$baseline" "$out"
