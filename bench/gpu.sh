#!/usr/bin/env bash
# One short call on a machine with a real GPU: parity, whole-case agreement
# and the CPU/GPU benchmark ladder, all printed (and copied under $OUT when set).
#
#   bench/gpu.sh prepare    # here: build, strip and stage the binaries in bench/bin
#   bench/gpu.sh            # on the GPU machine (cargo may be offline there)
#
# The GPU machine of the device tool reaches no registry, so the binaries are
# built here and carried (run's carry: ["bench/bin"]). Environment:
#   SIZES (default 10000,100000,1000000,4000000), FLUID_SIZES (10000,100000,1000000),
#   SECONDS_PER (2), THREADS (all cores),
#   CASE_A_DP (5e-5), CASE_D_DP (6.25e-5: 10^6 particles), SKIP_CASE_D=1 to leave it out,
#   CASE_F_DP (1.25e-4), CASE_F_TMAX (2e-3), CASE_F_STEP (2 symplectic, 1 Verlet), SKIP_CASE_F=1,
#   CASE_WALL_MAX (180: seconds each of the case D and F runs may take; a run
#   that reaches it stops with a checkpoint and its rate is printed, so one
#   call never runs past the device's per-call limit).
set -uo pipefail
cd "$(dirname "$0")/.."
bin=bench/bin

if [ "${1:-}" = prepare ]; then
    set -e
    cargo build --release --workspace --quiet
    cargo test --release --test gpu_parity --test gpu_fluid_parity --no-run --quiet 2>/dev/null
    rm -rf "$bin" && mkdir -p "$bin"
    for b in gencase lpmsph-solver lpmsph-bench lpmsph-sif; do cp target/release/$b "$bin/"; done
    t=$(ls -t target/release/deps/gpu_parity-* | grep -v '\.d$' | head -1)
    cp "$t" "$bin/gpu_parity"
    t=$(ls -t target/release/deps/gpu_fluid_parity-* | grep -v '\.d$' | head -1)
    cp "$t" "$bin/gpu_fluid_parity"
    strip "$bin"/*
    du -sh "$bin"
    exit 0
fi

[ -x "$bin/lpmsph-solver" ] || { echo "bench/gpu.sh: $bin is empty: run 'bench/gpu.sh prepare' first and carry bench/bin" >&2; exit 1; }
out=${OUT:-/tmp/lpmsph-gpu}
mkdir -p "$out"
log="$out/gpu.log"
exec > >(tee "$log") 2>&1
threads=${THREADS:-$(nproc)}
echo "== machine: $(date -u +%FT%TZ), $(nproc) cores"
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.mem --format=csv 2>/dev/null || true

echo "== parity: every kernel against its CPU f32 twin"
"$bin/gpu_parity" --test-threads 1 2>&1 | grep -E "^test |test result"
echo "== fluid parity: sph_* kernels (cells, sps, interaction, dt, integrate) against CpuFluid"
"$bin/gpu_fluid_parity" --test-threads 1 --nocapture 2>&1 | grep -E "^test |test result|particles|advance:"

echo "== whole cases at CI size, GPU against CPU"
work=$(mktemp -d)
k_last() { "$bin/lpmsph-sif" "$1" --case "$2" --last 2>&1 | grep -o 'K_I = [0-9.e+-]*' | head -1; }
gen_run() { # case vars... -> runs cpu and gpu
    local name=$1 case=$2; shift 2
    "$bin/gencase" "$case" "$work/$name" --quiet "$@" || return 1
    for be in cpu gpu; do
        /usr/bin/time -f "$name $be: %e s wall" "$bin/lpmsph-solver" "$work/$name" --out "$work/$name/$be" --backend $be --threads "$threads" --quiet || echo "$name $be: FAILED"
        grep -E "^(backend|steps|wall_s|bond_updates_per_s|failed_particles|first_fracture)" "$work/$name/$be/Run.summary" | tr '\n' ' '; echo
    done
}
gen_run caseA xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml --var dp="${CASE_A_DP:-5e-5}"
echo "case A K_I: cpu $(k_last "$work/caseA/cpu" "$work/caseA"), gpu $(k_last "$work/caseA/gpu" "$work/caseA")"
gen_run caseC xml_cases/C_dynamic_sif/CaseC_step_Def.xml
echo "case C K_I at the end: cpu $(k_last "$work/caseC/cpu" "$work/caseC"), gpu $(k_last "$work/caseC/gpu" "$work/caseC")"
gen_run caseD xml_cases/D_crack_branching/CaseD_Def.xml --var dp=5e-4

echo "== benchmark ladder (CPU $threads threads and GPU, same run): solid, then the fluid (sph_* kernels)"
"$bin/lpmsph-bench" --sizes "${SIZES:-10000,100000,1000000,4000000}" --backends cpu,gpu --threads "$threads" \
    --seconds "${SECONDS_PER:-2}" --fracture --bandwidth "${BANDWIDTH:-3.35e12}" \
    --fluid-sizes "${FLUID_SIZES:-10000,100000,1000000}"

wall_max=${CASE_WALL_MAX:-180}
report() { # run dir, stderr file: Run.summary, or where a --wall-max stop left the run
    if [ -f "$1/Run.summary" ]; then
        grep -E "^(backend|particles|steps|wall_s|bond_updates_per_s|fluid_side_particles|fluid_steps|fluid_particle_steps_per_s|failed_particles|first_fracture)" "$1/Run.summary"
    else
        grep -E "stopped by|error" "$2" || echo "no Run.summary and no stop line: see $2"
        tail -1 "$1/Run.csv" | awk -F, '{print "last Run.csv row: t " $1 " s, step " $2 ", wall " $NF " s"}'
    fi
}
if [ -z "${SKIP_CASE_D:-}" ]; then
    dp=${CASE_D_DP:-6.25e-5}
    echo "== case D at Dp = $dp m on the GPU (outputs every 5 us)"
    sed 's/key="TimeOut" value="[^"]*"/key="TimeOut" value="5e-6"/' xml_cases/D_crack_branching/CaseD_Def.xml > "$work/CaseD_fine.xml"
    cp xml_cases/D_crack_branching/reference.csv "$work/" 2>/dev/null || true
    "$bin/gencase" "$work/CaseD_fine.xml" "$work/caseDfine" --var dp="$dp" --quiet
    /usr/bin/time -f "case D dp=$dp gpu: %e s wall" "$bin/lpmsph-solver" "$work/caseDfine" --backend gpu --quiet --wall-max "$wall_max" 2> "$work/caseD.err"
    cat "$work/caseD.err" | grep -v "stopped by"; report "$work/caseDfine" "$work/caseD.err"
fi
if [ -z "${SKIP_CASE_F:-}" ]; then
    # The coupled step (fluid + solid on the GPU): case F with its crack, short
    # at the paper's Dp = 0.125 mm (about 1.1 million particles), then on to
    # the failure when the budget allows (CASE_F_TMAX).
    dp=${CASE_F_DP:-1.25e-4}
    step=${CASE_F_STEP:-2}
    echo "== case F (cracked Rahimi plate) at Dp = $dp m, coupled, StepAlgorithm $step, on the GPU"
    "$bin/gencase" xml_cases/F_rahimi_plate/RahimiCrack_Def.xml "$work/caseF" --var dp="$dp" --var tmax="${CASE_F_TMAX:-2e-3}" --var step="$step" --quiet
    /usr/bin/time -f "case F dp=$dp gpu: %e s wall" "$bin/lpmsph-solver" "$work/caseF" --backend gpu --quiet --wall-max "$wall_max" 2> "$work/caseF.err"
    cat "$work/caseF.err" | grep -v "stopped by"; report "$work/caseF" "$work/caseF.err"
fi
rm -rf "$work"
echo "== done; log in $log"
