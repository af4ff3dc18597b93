#!/usr/bin/env bash
# The speed figures of benchmarks/RESULTS.md's round tables, one command after the other, each output kept.
#
#   bash benchmarks/idle_suite.sh OUT_DIR [GROUP ...]
#
# Run it on an idle machine (nothing else running: no build, no test, no second benchmark), from the
# repository root, with `racingline` installed (`pip install -e '.[dev]'`, release build) and the Rust
# examples built (`cargo build --release -p racingline --examples`). GROUPs: collision, robots, strategies,
# smooth, demo, tspn, mennell (7 hardest Mennell instances at 60 s: about 8 minutes); default: all but
# mennell. Each command's output goes to OUT_DIR/NAME.txt; OUT_DIR/summary.txt lists every command with its
# wall time and the load average before it.
set -u
out=${1:?usage: idle_suite.sh OUT_DIR [GROUP ...]}
shift
groups=${*:-collision robots strategies smooth demo tspn}
mkdir -p "$out"
py=${PYTHON:-python}
rl=${RACINGLINE:-racingline}
ex=target/release/examples

run() { # NAME COMMAND...
    local name=$1
    shift
    local load
    load=$(cut -d' ' -f1 /proc/loadavg)
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >"$out/$name.txt" 2>&1
    local rc=$?
    t1=$(date +%s.%N)
    printf '%-28s rc=%d  %7.1f s  load %s  %s\n' "$name" "$rc" "$(echo "$t1 - $t0" | bc)" "$load" "$*" \
        | tee -a "$out/summary.txt"
}

for g in $groups; do
    case $g in
    collision)
        run checks taskset -c 0 "$py" benchmarks/collision/bench_checks.py --fcl-n 0
        run fcl taskset -c 0 "$py" benchmarks/collision/bench_fcl.py
        run motion taskset -c 0 "$py" benchmarks/collision/bench_motion.py --motions 10000
        run planner taskset -c 0 "$py" benchmarks/collision/bench_planner.py --pairs 100
        run demo_solids "$py" benchmarks/collision-plan/demo_solids.py --runs 1 --fixed-work 30
        ;;
    robots)
        run ik_ur_solver taskset -c 0 $ex/kinematics_throughput solver 1000000 ur10e
        run ik_ur_robot taskset -c 0 $ex/kinematics_throughput ik 1000000 ur10e
        run ik_opw taskset -c 0 $ex/kinematics_throughput ik 1000000
        ;;
    strategies)
        for cell in plastic-cover dashboard-casing; do
            for metric in time cspace; do
                run "c1c2_${cell}_${metric}" /usr/bin/time -v $ex/sequence_table --metric=$metric $cell c1-c2
                run "c1plusc2_${cell}_${metric}" /usr/bin/time -v $ex/sequence_table --metric=$metric $cell c1+c2
            done
        done
        ;;
    smooth)
        for case in plastic-cover/rectangle plastic-cover/circle c-arm; do
            run "smooth_${case//\//_}" "$rl" smooth "$case" --frequency 500 --json
        done
        ;;
    demo)
        rm -rf "$out/demo"
        run demo /usr/bin/time -v "$rl" demo --no-progress --out "$out/demo"
        run demo_verify "$rl" verify "$out/demo/plan.json"
        ;;
    tspn)
        run gentilini "$py" benchmarks/tspn/bench_families.py --table gentilini --repeat 20
        ;;
    mennell)
        run mennell7 "$py" benchmarks/tspn/bench_families.py --table mennell \
            --only bubbles7,bubbles8,bubbles9,bonus1000,team4_400,team5_499,team3_300 --limit 60
        ;;
    *)
        echo "unknown group $g" >&2
        exit 2
        ;;
    esac
done
