#!/usr/bin/env bash
# Runs the campaigns of docs/results.md and regenerates the page.
#
#   tools/results/results.sh [--trials N] [--quick] [--only a,b,...] [--profiles lab,paper] [--runs DIR] [--jobs J]
#                            [--page-only]
#
# Campaigns (--only takes these names; default: all), each into RUNS/<folder>
# with the command it ran in RUNS/<folder>/command.txt:
#   table1      vsgrasp-trials, the paper's linf sweep (l0 0.06, l0' 3; linf 0.02, 0.07, 0.1), lab profile
#   table2      vsgrasp-trials, PBVS and open loop on the same seeds, per profile (--profiles, default lab,paper)
#   fig2        vsgrasp-hand-bench, roundel and QR plates on the same views
#   latency     vsgrasp-trials --realtime --latency, the loop's wall-time latency per stage
#   throughput  vsgrasp-sim --bench (the lab campaign's wall time comes from table2)
#   disturb     vsgrasp-trials --disturb push and light,occluder, and undisturbed, lab profile, each with
#               the servo following the object (latch_object: false) and latching it (true), same seeds;
#               the push campaign also runs the open loop
#   markerless  vsgrasp-trials --hand-plate none (the model-based hand tracker) and --hand-detector fused,
#               lab profile, against table2's roundel PBVS on the same seeds
# The stage times and Fig. 4 / 5 come from table2's lab campaign. --trials N
# (default 100) trials per row; --quick: 3 trials per row, a small hand bench,
# 1 latency trial. --page-only reruns nothing. Then vsgrasp-results writes
# docs/results.md from docs/results/template.md and whatever RUNS holds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${VSGRASP_BUILD_DIR:-$ROOT/build}/bin"
RUNS="$ROOT/build/runs/results"
TRIALS=100
JOBS=2
QUICK=0
PAGE_ONLY=0
ONLY="table1,table2,fig2,latency,throughput,disturb,markerless"
PROFILES="lab,paper"
# The seeds of every row: trial i of every group uses SEED + i.
SEED=1000
LATENCY_TRIALS=3
# Table 1's ARM_SERVO time-out (s of sim time), instead of the servo's 60: at
# linf 0.02 the Approach alone takes about 90 s, the descent as long again.
SWEEP_ARM_TIMEOUT=300

while [ $# -gt 0 ]; do
  case "$1" in
    --trials) TRIALS="${2:?--trials needs a number}"; shift ;;
    --quick) QUICK=1 ;;
    --only) ONLY="${2:?--only needs names}"; shift ;;
    --profiles) PROFILES="${2:?--profiles needs names}"; shift ;;
    --runs) RUNS="${2:?--runs needs a folder}"; shift ;;
    --jobs) JOBS="${2:?--jobs needs a number}"; shift ;;
    --page-only) PAGE_ONLY=1 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "results.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
[[ "$TRIALS" =~ ^[1-9][0-9]*$ ]] || { echo "results.sh: --trials needs a positive number" >&2; exit 2; }
if [ "$QUICK" = 1 ]; then
  TRIALS=3
  LATENCY_TRIALS=1
fi
HAND_BENCH_ARGS=()
[ "$QUICK" = 1 ] && HAND_BENCH_ARGS=(--views 20 --repeats 3)

for b in vsgrasp-trials vsgrasp-results vsgrasp-hand-bench vsgrasp-sim; do
  [ -x "$BIN/$b" ] || { echo "results.sh: $BIN/$b not built (cmake --build build)" >&2; exit 2; }
done
mkdir -p "$RUNS"
say() { printf '[results] %s\n' "$*" >&2; }
wanted() { [[ ",$ONLY," == *",$1,"* ]]; }
for name in ${ONLY//,/ }; do
  case "$name" in table1|table2|fig2|latency|throughput|disturb|markerless) ;; *) echo "results.sh: no campaign '$name'" >&2; exit 2 ;; esac
done
# The profiles vsgrasp-trials offers (--profile came with the paper scenario).
has_profiles=0
# (The help is read whole first: `grep -q` on the pipe would exit at the first match and, under
# pipefail, the SIGPIPE of vsgrasp-trials would make the test fail at random.)
trials_help="$("$BIN/vsgrasp-trials" --help 2>&1 || true)"
[[ "$trials_help" == *--profile* ]] && has_profiles=1

# run_trials FOLDER ARGS...: one vsgrasp-trials campaign, its command line in FOLDER/command.txt.
status=0
run_trials() {
  local name="$1" dir="$RUNS/$1" rc=0
  shift
  rm -rf "$dir"
  mkdir -p "$dir"
  local cmd=(build/bin/vsgrasp-trials "$@" --out "${dir#"$ROOT"/}")
  echo "${cmd[*]}" >"$dir/command.txt"
  say "${cmd[*]}"
  (cd "$ROOT" && "$BIN/vsgrasp-trials" "$@" --out "$dir") || rc=$?
  if [ "$rc" -ne 0 ]; then
    say "vsgrasp-trials exit $rc for $name (see $dir/logs)"
    status=1
    [ "$rc" -eq 130 ] && exit 130  # interrupted: stop here
  fi
}

if [ "$PAGE_ONLY" = 0 ]; then
  profile_lab=()
  [ "$has_profiles" = 1 ] && profile_lab=(--profile lab)
  if wanted table2 && [[ ",$PROFILES," == *",lab,"* ]]; then
    run_trials table2-lab --trials "$TRIALS" --seed "$SEED" --mode pbvs --compare-open-loop --jobs "$JOBS" \
      "${profile_lab[@]+"${profile_lab[@]}"}"
  fi
  if wanted table2; then
    if [[ ",$PROFILES," != *",paper,"* ]]; then
      say "Table 2 for the paper profile not run (--profiles $PROFILES)"
    elif [ "$has_profiles" = 1 ]; then
      run_trials table2-paper --trials "$TRIALS" --seed "$SEED" --mode pbvs --compare-open-loop --jobs "$JOBS" \
        --profile paper
    else
      say "vsgrasp-trials has no --profile yet: Table 2 for the paper profile not run"
    fi
  fi
  if wanted table1; then
    # The paper's gains keep lambda between 0.02 and 0.1 per second: from the
    # few centimetres ARM_SERVO starts with, the error needs one to four minutes
    # to reach a millimetre, past the servo's 60 s ARM_SERVO time-out. The sweep
    # gives ARM_SERVO SWEEP_ARM_TIMEOUT s (a copy of servo.yaml with arm_timeout
    # set, in the campaign's folder) and each trial the time to use it.
    mkdir -p "$RUNS"
    sweep_config="$RUNS/table1-servo.yaml"
    grep -v '^arm_timeout:' "$ROOT/processes/servo/servo.yaml" >"$sweep_config"
    echo "arm_timeout: $SWEEP_ARM_TIMEOUT  # s: Table 1's sweep (tools/results/results.sh)" >>"$sweep_config"
    run_trials table1 --trials "$TRIALS" --seed "$SEED" --mode pbvs --gain 0.06,0.1,3 --sweep-linf 0.02,0.07,0.1 \
      --sweep-only --jobs "$JOBS" --no-plots --servo-config "${sweep_config#"$ROOT"/}" \
      --timeout-per-trial "$((SWEEP_ARM_TIMEOUT + 60))" "${profile_lab[@]+"${profile_lab[@]}"}"
    cp "$sweep_config" "$RUNS/table1/servo.yaml"
  fi
  if wanted disturb; then
    # The two object modes of stage 2, as copies of servo.yaml with latch_object set.
    mkdir -p "$RUNS"
    for m in follow latched; do
      v=false
      [ "$m" = latched ] && v=true
      grep -v '^latch_object:' "$ROOT/processes/servo/servo.yaml" >"$RUNS/servo-$m.yaml"
      echo "latch_object: $v  # tools/results/results.sh: the $m campaigns" >>"$RUNS/servo-$m.yaml"
    done
    for m in follow latched; do
      extra=()
      [ "$m" = follow ] && extra=(--compare-open-loop)
      run_trials "disturb-push-$m" --trials "$TRIALS" --seed "$SEED" --mode pbvs --disturb push --jobs "$JOBS" \
        --no-plots --servo-config "${RUNS#"$ROOT"/}/servo-$m.yaml" "${extra[@]+"${extra[@]}"}" \
        "${profile_lab[@]+"${profile_lab[@]}"}"
      run_trials "disturb-light-occluder-$m" --trials "$TRIALS" --seed "$SEED" --mode pbvs --disturb light,occluder \
        --jobs "$JOBS" --no-plots --servo-config "${RUNS#"$ROOT"/}/servo-$m.yaml" "${profile_lab[@]+"${profile_lab[@]}"}"
      run_trials "undisturbed-$m" --trials "$TRIALS" --seed "$SEED" --mode pbvs --jobs "$JOBS" --no-plots \
        --servo-config "${RUNS#"$ROOT"/}/servo-$m.yaml" "${profile_lab[@]+"${profile_lab[@]}"}"
    done
  fi
  if wanted markerless; then
    # The hand without markers (the model-based hand tracker) and the fused detector, on Table 2's lab seeds.
    run_trials markerless --trials "$TRIALS" --seed "$SEED" --mode pbvs --hand-plate none --jobs "$JOBS" --no-plots \
      "${profile_lab[@]+"${profile_lab[@]}"}"
    run_trials markerless-fused --trials "$TRIALS" --seed "$SEED" --mode pbvs --hand-detector fused --jobs "$JOBS" \
      --no-plots "${profile_lab[@]+"${profile_lab[@]}"}"
  fi
  if wanted latency; then
    run_trials latency --trials "$LATENCY_TRIALS" --seed "$SEED" --mode pbvs --realtime --latency --jobs 1 --no-plots \
      "${profile_lab[@]+"${profile_lab[@]}"}"
  fi
  if wanted fig2; then
    mkdir -p "$RUNS/fig2"
    # Both plates, not dot2 (vpDot2's whole-image search takes up to a second a frame).
    cmd=(build/bin/vsgrasp-hand-bench --only roundel,qr --seed 2024 "${HAND_BENCH_ARGS[@]+"${HAND_BENCH_ARGS[@]}"}")
    echo "${cmd[*]}" >"$RUNS/fig2/command.txt"
    say "${cmd[*]}"
    # --json: the figures to a file of their own (ViSP prints some warnings on stdout).
    "$BIN/vsgrasp-hand-bench" "${cmd[@]:1}" --json "$RUNS/fig2/hand_bench.json" >&2 ||
      { say "vsgrasp-hand-bench failed"; status=1; }
  fi
  if wanted throughput; then
    mkdir -p "$RUNS/sim-bench"
    # The images as the trial jobs publish them (vsgrasp-trials --image-format, default gray).
    echo "build/bin/vsgrasp-sim --bench --format gray" >"$RUNS/sim-bench/command.txt"
    say "vsgrasp-sim --bench --format gray"
    "$BIN/vsgrasp-sim" --bench --format gray >"$RUNS/sim-bench/sim_bench.json" || { say "vsgrasp-sim --bench failed"; status=1; }
  fi
fi

# From the checkout, with RUNS relative to it when it is inside: the page names the folders as a
# user in the checkout types them, not as this machine's absolute paths.
cd "$ROOT"
"$BIN/vsgrasp-results" --runs "${RUNS#"$ROOT"/}" --template "$ROOT/docs/results/template.md" --out "$ROOT/docs/results.md" \
  --figures "$ROOT/docs/results" || status=1
exit "$status"
