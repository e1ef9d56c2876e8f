#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, the fuzz preset: clang, ASan + UBSan, build/fuzz) and
# runs each for SECONDS (libFuzzer's fork mode: a finding is saved and fuzzing goes on), seeded
# with the catalogue of broken inputs and the valid files of tests/catalogue/, then prints a
# summary: executions, coverage (edges, features), corpus size, findings.
# Usage: scripts/fuzz.sh [TARGET|all|list] [SECONDS]     (default: all, 60 seconds each)
# Installs clang and libFuzzer (Debian: clang, libclang-rt-14-dev) when they are missing; CI does
# not fuzz, so scripts/setup.sh does not. Targets run one after the other, never in parallel.
# The corpus each target grows is kept in build/fuzz/corpus/TARGET between runs; an input that
# crashes is saved in build/fuzz/findings/TARGET/ (add it to the catalogue: docs/reliability.md).
# Exit status: 0 when nothing was found, 1 when a target found something.
set -euo pipefail
cd "$(dirname "$0")/.."

TARGETS=(fuzz_mesh_obj fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_off fuzz_style
         fuzz_hair_hair fuzz_hair_data fuzz_hair_tfx fuzz_hair_obj fuzz_hair_usda)
which="${1:-all}"
seconds="${2:-60}"
if [ "$which" = "list" ]; then
  printf '%s\n' "${TARGETS[@]}"
  exit 0
fi
if [ "$which" = "all" ]; then
  run=("${TARGETS[@]}")
elif printf '%s\n' "${TARGETS[@]}" | grep -qx "$which"; then
  run=("$which")
else
  echo "fuzz.sh: unknown target '$which' (one of: all ${TARGETS[*]})" >&2
  exit 2
fi
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2;; esac

# clang and libFuzzer's runtime.
missing=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "fuzz.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ -f build/fuzz/build.ninja ] || cmake --preset fuzz >/dev/null
cmake --build build/fuzz --target "${run[@]}"

# Seeds by the file name endings each target reads, from the catalogue (broken inputs) and its
# valid files; a dictionary of the format's words where it has them.
seeds_for() {
  case "$1" in
    fuzz_mesh_obj) echo "mesh/*.obj valid/head.obj";;
    fuzz_mesh_ply) echo "mesh/*.ply valid/head.ply";;
    fuzz_mesh_stl) echo "mesh/*.stl valid/head.stl";;
    fuzz_mesh_off) echo "mesh/*.off valid/head.off";;
    fuzz_style) echo "style/*.json valid/style.json";;
    fuzz_hair_hair) echo "hair/*.hair valid/strands.hair";;
    fuzz_hair_data) echo "hair/*.data valid/strands.data";;
    fuzz_hair_tfx) echo "hair/*.tfx valid/strands.tfx valid/strands3.tfx";;
    fuzz_hair_obj) echo "hair/*.obj valid/strands.obj";;
    fuzz_hair_usda) echo "hair/*.usda hair/*.usd valid/strands.usda";;
  esac
}
dict_for() {
  case "$1" in
    fuzz_mesh_obj|fuzz_hair_obj) echo tests/fuzz/obj.dict;;
    fuzz_mesh_ply) echo tests/fuzz/ply.dict;;
    fuzz_mesh_stl) echo tests/fuzz/stl.dict;;
    fuzz_mesh_off) echo tests/fuzz/off.dict;;
    fuzz_style) echo tests/fuzz/json.dict;;
    fuzz_hair_usda) echo tests/fuzz/usda.dict;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
summary=build/fuzz/summary.tsv
printf 'target\tseconds\texecutions\texec_per_s\tcoverage\tfeatures\tcorpus\toom/timeout/crash\tnew_findings\n' > "$summary"
found=0
for t in "${run[@]}"; do
  corpus=build/fuzz/corpus/$t
  seeds=build/fuzz/seeds/$t
  findings=build/fuzz/findings/$t
  log=build/fuzz/logs/$t.log
  mkdir -p "$corpus" "$seeds" "$findings" build/fuzz/logs
  rm -f "$seeds"/*
  for pattern in $(seeds_for "$t"); do
    for f in tests/catalogue/$pattern; do
      [ -f "$f" ] && cp "$f" "$seeds/$(echo "${f#tests/catalogue/}" | tr / _)"
    done
  done
  dict=$(dict_for "$t")
  before=$(find "$findings" -type f | wc -l)
  echo "fuzz.sh: $t for ${seconds} s (seeds: $(ls "$seeds" | wc -l); log: $log)"
  set +e
  # Fork mode: a finding is saved and the campaign goes on, so one run can find several.
  "build/fuzz/tests/fuzz/$t" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 \
    -max_len=32768 -artifact_prefix="$findings/" ${dict:+-dict="$dict"} "$corpus" "$seeds" \
    > "$log" 2>&1
  rc=$?
  set -e
  after=$(find "$findings" -type f | wc -l)
  new=$((after - before))
  if [ "$rc" -ne 0 ] || [ "$new" -gt 0 ]; then found=1; fi
  # The fork driver's last status line: "#EXECS: cov: C ft: F corp: N exec/s R oom/timeout/crash: ..."
  last=$(grep -E '^#[0-9]+: cov: ' "$log" | tail -1 || true)
  execs=$(echo "$last" | sed -n 's/^#\([0-9]*\):.*/\1/p')
  rate=$(echo "$last" | sed -n 's/.*exec\/s \([0-9]*\).*/\1/p')
  cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
  bad=$(echo "$last" | sed -n 's/.*oom\/timeout\/crash: \([0-9\/]*\).*/\1/p')
  corp=$(ls "$corpus" | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "$corp" "${bad:-?}" "$new" >> "$summary"
  if [ "$new" -gt 0 ] || [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $t FOUND something (exit $rc): $(ls -t "$findings" | head -3 | tr '\n' ' ')"
    grep -m5 -E 'ERROR|runtime error|invariant broken|out-of-memory|deadly signal' "$log" || true
  fi
done

echo
column -t -s $'\t' "$summary"
echo "(summary: $summary; findings: build/fuzz/findings/)"
exit "$found"
