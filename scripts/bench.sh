#!/usr/bin/env bash
# Builds the release preset and runs the generation benchmark: 5 repetitions, medians reported.
# Extra arguments go to Google Benchmark (e.g. --benchmark_filter=100000).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
exec build/release/benchmarks/bench_generation --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true "$@"
