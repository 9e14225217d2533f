#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time each, on the
# repository's seed corpus (fuzz/corpus/<surface>/, read only) and a scratch
# corpus under the build folder, and prints a JSON summary per target: runs,
# exec/s, corpus size, coverage gained over the seeds, crashes (the saved
# inputs). Also writes the summary as JSON and as a Markdown fragment.
#
#   fuzz/run_fuzzers.sh --build build-fuzz [SECONDS] [--only a,b] [--report-md FILE] [--json FILE]
#
# `./vsgrasp bench fuzz [SECONDS] [...]` builds build-fuzz/ and calls this.
# Exit code: 0 when no target crashed, 1 otherwise, 2 on a usage error.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD=""
SECONDS_EACH=60
ONLY=""
REPORT_MD=""
JSON_OUT=""
RSS_MB=2048
UNIT_TIMEOUT=10
ARGS_SEEN=("$@")

die() { printf '[vsgrasp] error: %s\n' "$*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="$2"; shift 2 ;;
    --only) ONLY="$2"; shift 2 ;;
    --report-md) REPORT_MD="$2"; shift 2 ;;
    --json) JSON_OUT="$2"; shift 2 ;;
    --rss-limit-mb) RSS_MB="$2"; shift 2 ;;
    [0-9]*) SECONDS_EACH="$1"; shift ;;
    *) die "unknown argument '$1' (usage: bench fuzz [SECONDS] [--only a,b] [--report-md FILE] [--json FILE])" ;;
  esac
done
[ -n "$BUILD" ] || die "--build DIR is required"
[[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] && [ "$SECONDS_EACH" -gt 0 ] || die "SECONDS must be a positive integer"
BUILD="$(cd "$BUILD" && pwd)"
RUNS="$BUILD/fuzz-runs"
[ -n "$REPORT_MD" ] || REPORT_MD="$BUILD/fuzz-report.md"
[ -n "$JSON_OUT" ] || JSON_OUT="$BUILD/fuzz-summary.json"

# The surfaces in the order of fuzz/CMakeLists.txt.
mapfile -t SURFACES < <(sed -n '/^set(VSGRASP_FUZZ_SURFACES/,/)/p' "$ROOT/fuzz/CMakeLists.txt" |
  sed -e 's/set(VSGRASP_FUZZ_SURFACES//' -e 's/)//' | tr ' ' '\n' | sed '/^$/d')
if [ -n "$ONLY" ]; then
  IFS=',' read -r -a SURFACES <<<"$ONLY"
fi

# Value of "key: N" on libFuzzer's last status line containing it (DONE, or
# the last pulse before a crash), or of a final stat line.
last_field() {  # log key
  awk -v k="$2" '{ for (i = 1; i < NF; ++i) if ($i == k ":") v = $(i + 1) } END { print (v == "" ? 0 : v) }' "$1"
}
inited_field() {  # log key: the value at INITED (the seeds alone)
  awk -v k="$2" '/INITED/ { for (i = 1; i < NF; ++i) if ($i == k ":") { print $(i + 1); exit } }' "$1"
}
stat_field() {  # log name
  awk -v k="stat::$2:" '$1 == k { v = $2 } END { print (v == "" ? 0 : v) }' "$1"
}

started="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
t_all=$SECONDS
json_rows=()
md_rows=()
total_crashes=0
for s in "${SURFACES[@]}"; do
  exe="$BUILD/bin/vsgrasp-fuzz-${s//_/-}"
  seeds="$ROOT/fuzz/corpus/$s"
  [ -x "$exe" ] || die "not built: $exe"
  [ -d "$seeds" ] || die "no seed corpus: $seeds"
  out="$RUNS/$s"
  rm -rf "$out"
  mkdir -p "$out/corpus" "$out/artifacts"
  printf '[vsgrasp] fuzz %-15s %3d s ...' "$s" "$SECONDS_EACH" >&2
  # New inputs go to the scratch corpus (the first folder); the seeds are only read.
  rc=0
  "$exe" -max_total_time="$SECONDS_EACH" -rss_limit_mb="$RSS_MB" -malloc_limit_mb="$RSS_MB" \
    -timeout="$UNIT_TIMEOUT" -print_final_stats=1 -artifact_prefix="$out/artifacts/" \
    "$out/corpus" "$seeds" >"$out/fuzz.log" 2>&1 || rc=$?
  log="$out/fuzz.log"
  runs="$(stat_field "$log" number_of_executed_units)"
  eps="$(stat_field "$log" average_exec_per_sec)"
  new_units="$(stat_field "$log" new_units_added)"
  rss="$(stat_field "$log" peak_rss_mb)"
  cov="$(last_field "$log" cov)"
  ft="$(last_field "$log" ft)"
  cov0="$(inited_field "$log" cov)"
  ft0="$(inited_field "$log" ft)"
  seeds_n="$(find "$seeds" -type f | wc -l)"
  corpus_n="$(find "$out/corpus" -type f | wc -l)"
  mapfile -t crashes < <(find "$out/artifacts" -type f | sort)
  ncrash="${#crashes[@]}"
  if [ "$rc" -ne 0 ] && [ "$ncrash" -eq 0 ]; then ncrash=1; fi  # died without saving an input
  total_crashes=$((total_crashes + ncrash))
  kinds="$(for c in "${crashes[@]+"${crashes[@]}"}"; do basename "$c" | sed 's/-.*//'; done | sort | uniq -c |
    awk '{ printf "%s%s x%d", (NR > 1 ? ", " : ""), $2, $1 }')"
  printf ' %s runs, %s exec/s, cov %s -> %s, %s crash(es)\n' "$runs" "$eps" "${cov0:-0}" "$cov" "$ncrash" >&2
  files_json="$(for c in "${crashes[@]+"${crashes[@]}"}"; do printf '"%s",' "$c"; done | sed 's/,$//')"
  json_rows+=("$(printf '{"target": "%s", "seconds": %d, "runs": %s, "exec_per_s": %s, "seed_inputs": %d, "new_inputs": %d, "corpus_after": %d, "cov_seeds": %s, "cov_after": %s, "new_cov": %d, "features_seeds": %s, "features_after": %s, "peak_rss_mb": %s, "crashes": %d, "crash_inputs": [%s], "log": "%s"}' \
    "$s" "$SECONDS_EACH" "$runs" "$eps" "$seeds_n" "$new_units" "$corpus_n" "${cov0:-0}" "$cov" \
    "$((cov - ${cov0:-0}))" "${ft0:-0}" "$ft" "$rss" "$ncrash" "$files_json" "${log#"$ROOT"/}")")
  md_rows+=("$(printf '| `%s` | %s | %s | %d + %d | %s -> %s (+%d) | %s |' "$s" "$runs" "$eps" "$seeds_n" "$new_units" \
    "${cov0:-0}" "$cov" "$((cov - ${cov0:-0}))" "$( [ "$ncrash" -eq 0 ] && echo 0 || echo "$ncrash (${kinds:-exit $rc})")")")
done
elapsed=$((SECONDS - t_all))

{
  printf '{"benchmark": "fuzz", "started": "%s", "seconds_per_target": %d, "wall_s": %d, "sanitizers": "address,undefined", "targets": [\n' \
    "$started" "$SECONDS_EACH" "$elapsed"
  for i in "${!json_rows[@]}"; do
    printf '  %s%s\n' "${json_rows[$i]}" "$( [ "$i" -lt $((${#json_rows[@]} - 1)) ] && echo , )"
  done
  printf '], "total_crashes": %d}\n' "$total_crashes"
} >"$JSON_OUT"

cmdline="./vsgrasp bench fuzz ${ARGS_SEEN[*]}"
cmdline="$(printf '%s' "$cmdline" | sed -e 's/--build [^ ]* *//' -e 's/ *$//')"
{
  printf '### Fuzzing\n\n'
  printf 'libFuzzer (clang 14) with AddressSanitizer and UndefinedBehaviorSanitizer, %d s per target, one job, ' "$SECONDS_EACH"
  printf 'seeded from `fuzz/corpus/<target>/`; `-rss_limit_mb=%d -malloc_limit_mb=%d -timeout=%d`. ' "$RSS_MB" "$RSS_MB" "$UNIT_TIMEOUT"
  printf 'A crash is any input that breaks the loader'"'"'s contract (a value or its documented error; '
  printf 'see `fuzz/checks/include/vsgrasp/fuzz_checks/input_checks.hpp`), or makes ASan/UBSan report, leak, exceed the memory limit or time out.\n\n'
  printf '| target | runs | exec/s | inputs (seeds + new) | coverage (edges, seeds -> after) | crashes |\n'
  printf '|---|---|---|---|---|---|\n'
  printf '%s\n' "${md_rows[@]}"
  printf '\nMeasured %s, %d s in all, with:\n\n```sh\n%s\n```\n' "$started" "$elapsed" "$cmdline"
} >"$REPORT_MD"

cat "$JSON_OUT"
printf '[vsgrasp] fuzz summary: %s, Markdown: %s, runs and crash inputs: %s\n' "$JSON_OUT" "$REPORT_MD" "$RUNS" >&2
[ "$total_crashes" -eq 0 ]
