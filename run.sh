#!/usr/bin/env bash
# The main job end to end: build, gencase -> lpmsph-solver -> post-processing.
#
#   ./run.sh [CASE.xml] [OUTDIR] [gencase options, e.g. --var dp=2.5e-5]
#
# Default: case A (edge-cracked steel plate, RB crack, Dp = 0.05 mm) into
# out/CaseA_RB. Every step is checked; the script stops at the first failure
# with a non-zero exit code.
set -euo pipefail
cd "$(dirname "$0")"

case_file=${1:-xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml}
name=$(basename "$case_file" .xml)
name=${name%_Def}
out=${2:-out/$name}
shift $(( $# > 2 ? 2 : $# )) || true

step() { printf '\n== %s\n' "$*"; }
fail() { echo "run.sh: $*" >&2; exit 1; }

step "build (release)"
cargo build --release --workspace --quiet || fail "build failed"
bin=target/release

step "gencase $case_file -> $out"
"$bin/gencase" "$case_file" "$out" "$@" || fail "gencase failed"

step "lpmsph-solver $out"
"$bin/lpmsph-solver" "$out" || fail "solver failed"
[ -f "$out/Run.summary" ] || fail "solver did not finish ($out/Run.summary missing)"

# The solid's post-processing needs its snapshots (data/Part_*.bin); a
# fluid-only case writes PartFluid.pvd instead.
solid=no
compgen -G "$out/data/Part_*.bin" >/dev/null && solid=yes

if [ "$solid" = yes ] && grep -q '<crack' "$out/case.xml"; then
    step "lpmsph-sif: stress intensity factors"
    "$bin/lpmsph-sif" "$out" || fail "lpmsph-sif failed"
fi

if [ "$solid" = yes ] && [ -x "$bin/lpmsph-probe" ]; then
    step "lpmsph-probe: displacement and stress at the centre of the domain"
    centre=$(awk -F'"' '/<pointmin/{x0=$2; z0=$6} /<pointmax/{x1=$2; z1=$6} END{printf "%g,%g", (x0+x1)/2, (z0+z1)/2}' "$out/case.xml")
    "$bin/lpmsph-probe" "$out" --point "$centre" || fail "lpmsph-probe failed"
fi

if [ "$solid" = yes ] && [ -x "$bin/lpmsph-vtk" ]; then
    step "lpmsph-vtk: Sigma1 and Damage only"
    "$bin/lpmsph-vtk" "$out" --out "$out/vtk_sigma1" --vars Sigma1,Damage || fail "lpmsph-vtk failed"
fi

if grep -q '<validation>' "$out/case.xml"; then
    step "lpmsph-validate: the case's <validation> references"
    # Exit 2 means a reference is outside its tolerance (the table says
    # which): reported, not a failure of the job; 1 is an error.
    rc=0
    "$bin/lpmsph-validate" "$out" || rc=$?
    [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] || fail "lpmsph-validate failed"
fi

step "done"
cat "$out/Run.summary"
if [ "$solid" = yes ]; then
    echo "ParaView: open $out/Part.pvd (particles as points; colour by Sigma1, Damage or Displacement)"
fi
if [ -f "$out/PartFluid.pvd" ]; then
    echo "ParaView: open $out/PartFluid.pvd (fluid and wall particles; colour by Vel, Press or Rhop)"
fi
[ -f "$out/Gauges.csv" ] && echo "gauges: $out/Gauges.csv"
[ -f "$out/Floating.csv" ] && echo "floating bodies (centre, velocity, angle, force): $out/Floating.csv"
true
