#!/usr/bin/env bash
# Times `hairgen validate` (style loading, its head, validate_against_head) on styles of 10,000,
# 100,000 and 1,000,000 wisps (scripts/make_big_style.py, generated into a scratch folder and
# removed afterwards; never committed): the median of 5 runs (3 for 1M) of the wall time, the
# user CPU time and the peak resident memory (/usr/bin/time -v).
#   scripts/bench_validate.sh [HAIRGEN] [COUNTS...]
# HAIRGEN defaults to the release build's (scripts/setup.sh release builds it); COUNTS to
# 10000 100000 1000000. Wisp size: MAKE_BIG_STYLE_ARGS (default "--triangles 4
# --control-points 4", about 750 bytes a wisp).
set -euo pipefail
cd "$(dirname "$0")/.."
hairgen=${1:-build/release/hairgen/hairgen}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(10000 100000 1000000)
style_args=${MAKE_BIG_STYLE_ARGS:---triangles 4 --control-points 4}
[ -x "$hairgen" ] || { echo "bench_validate: no $hairgen (build it: scripts/setup.sh release)" >&2; exit 2; }

scratch=$(mktemp -d "${TMPDIR:-/tmp}/bench_validate.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

printf '| wisps | file | runs | wall (median) | user CPU (median) | peak memory (median) |\n'
printf '|---|---|---|---|---|---|\n'
for n in "${counts[@]}"; do
    style="$scratch/style_$n.json"
    # shellcheck disable=SC2086
    python3 scripts/make_big_style.py "$n" "$style" $style_args
    runs=5
    [ "$n" -ge 1000000 ] && runs=3
    walls=() users=() peaks=()
    for ((r = 0; r < runs; ++r)); do
        /usr/bin/time -v -o "$scratch/time" "$hairgen" validate --style "$style" > /dev/null
        walls+=("$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0;
                   for (i = 1; i <= n; ++i) s = s * 60 + t[i]; print s }' "$scratch/time")")
        users+=("$(awk -F': ' '/User time/ { print $2 }' "$scratch/time")")
        peaks+=("$(awk -F': ' '/Maximum resident/ { print $2 }' "$scratch/time")")
    done
    size=$(stat -c %s "$style")
    printf '| %s | %s MB | %d | %.2f s | %.2f s | %.0f MB |\n' "$n" "$((size / 1000000))" "$runs" \
        "$(printf '%s\n' "${walls[@]}" | median)" "$(printf '%s\n' "${users[@]}" | median)" \
        "$(printf '%s\n' "${peaks[@]}" | median | awk '{ print $1 / 1024 }')"
    rm -f "$style"
done
