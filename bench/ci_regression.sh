#!/usr/bin/env bash
# The short regression batch of CI (ctest RegressionBatch.AgainstCommittedBaseline): the jobs of
# bench/ci_jobs.yaml through `restock batch run`; then the exact gate, every trial's outcome against
# the committed bench/baselines/ci_outcomes.json (exit 1 on any change, naming the trial: the seeds
# are fixed and the budgets counted in work, so outcomes repeat on any machine), `restock report`,
# and the statistical gate against bench/baselines/ci.json (it also says which groups are too
# small for it to flag anything).
#   bench/ci_regression.sh RESTOCK OUT            run and compare
#   bench/ci_regression.sh RESTOCK OUT --update   run and rewrite both files (commit them with a reason)
set -euo pipefail
restock="${1:?path to the restock binary}"
out="${2:?batch folder}"
mode="${3:-}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
baseline="$repo/bench/baselines/ci.json"
outcomes="$repo/bench/baselines/ci_outcomes.json"
rm -rf "$out"
"$restock" batch run --jobs-file "$repo/bench/ci_jobs.yaml" --workers 2 --timeout-s 600 --progress-interval-s 30 --out "$out"
"$restock" batch status "$out"
if [ "$mode" = --update ]; then
  "$restock" regress --update --outcomes "$outcomes" "$out"
  "$restock" regress --update --baseline "$baseline" "$out"
  exit 0
fi
"$restock" report "$out" --baseline "$baseline"
status=0
"$restock" regress --outcomes "$outcomes" "$out" || status=1
"$restock" regress --baseline "$baseline" "$out" || status=1
exit $status
