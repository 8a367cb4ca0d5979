#!/bin/sh
# The sandfish side of one repose cross-check case: one quick-scale `repose --out` run per rolling
# form named (default: the first four), each report in OUTDIR/NAME/seedSEED/sandfish_<form>.txt.
# usage: sandfish_case.sh SANDFISH OUTDIR NAME SEED A,B,C,D,E,F,G,H,J,K [FORM ...]
#   FORM: constraint (the quick preset), explicit, relative_spin, rvd, relative_spin_spring,
#   rvd_spring, liggghts_epsd2
set -eu
sf=$1; out=$2; name=$3; seed=$4; set=$5
shift 5
[ $# -gt 0 ] || set -- constraint explicit relative_spin rvd
here=$(cd "$(dirname "$0")" && pwd)
d=$out/$name/seed$seed
mkdir -p "$d"
for form in "$@"; do
    case $form in
        constraint) scenario=--scale; file=quick ;;
        explicit) scenario=--scenario; file=$here/../../investigations/repose_quick_explicit_rolling/repose_quick_explicit_rolling.toml ;;
        relative_spin) scenario=--scenario; file=$here/../../investigations/repose_quick_relative_spin_no_cohesion/repose_quick_relative_spin.toml ;;
        rvd) scenario=--scenario; file=$here/../../investigations/repose_quick_rvd_no_cohesion/repose_quick_rvd.toml ;;
        relative_spin_spring) scenario=--scenario; file=$here/../../investigations/repose_quick_relative_spin_spring/repose_quick_relative_spin_spring.toml ;;
        rvd_spring) scenario=--scenario; file=$here/../../investigations/repose_quick_rvd_spring/repose_quick_rvd_spring.toml ;;
        liggghts_epsd2) scenario=--scenario; file=$here/repose_quick_liggghts_epsd2.toml ;;
        *) echo "unknown rolling form '$form'" >&2; exit 2 ;;
    esac
    "$sf" repose "$scenario" "$file" --set "$set" --seed "$seed" --out "$d/sandfish_$form" \
        > "$d/sandfish_$form.txt" 2>&1 || true
done
