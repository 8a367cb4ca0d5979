#!/bin/sh
# One repose cross-check case: sandfish (constraint, explicit-torque, relative-spin and RVD rolling
# resistance, sandfish_case.sh) and LIGGGHTS (cdt rolling, mu_r as given and x2 between grains), LIGGGHTS started
# from the settled fill of sandfish's explicit-torque run.
# usage: run_case.sh SANDFISH OUTDIR NAME SEED A,B,C,D,E,F,G,H,J,K   (paper units, K must be 0)
set -eu
sf=$1; out=$2; name=$3; seed=$4; set=$5
here=$(cd "$(dirname "$0")" && pwd)
d=$out/$name/seed$seed
mkdir -p "$d"
IFS=, read -r A B C D E F G H J K <<EOT
$set
EOT
"$here/sandfish_case.sh" "$sf" "$out" "$name" "$seed" "$set"
dt=$(sed -n 's/.*dt = \([0-9.e+-]*\) s.*/\1/p' "$d/sandfish_explicit.txt" | head -1)
nu=$(python3 -c "print(min(float('$A'), 0.499))")
ysoil=$(python3 -c "print(2.0*float('$C')*1e6*(1.0+$nu))")
mr2=$(python3 -c "print(2.0*float('$F'))")
python3 "$here/fill_to_data.py" "$d/sandfish_explicit/fill.csv" "$B" 0.2 0.15 > "$d/fill.data"
python3 "$here/tube_stl.py" 0.025 0.055 24 > "$d/tube.stl"
for variant in as_given:"$F" arm_x2:"$mr2"; do
    v=${variant%%:*}; mrpp=${variant#*:}
    liggghts -in "$here/in.repose" -var data "$d/fill.data" -var tube "$d/tube.stl" -var dt "$dt" \
        -var ysoil "$ysoil" -var nu "$nu" -var epp "$D" -var epw "$G" -var mupp "$E" -var mupw "$H" \
        -var mrpp "$mrpp" -var mrpw "$J" -var out "$d/liggghts_$v.dump" -log "$d/liggghts_$v.log" \
        -screen "$d/liggghts_$v.screen"
    python3 "$here/dump_to_csv.py" "$d/liggghts_$v.dump" > "$d/liggghts_$v.csv"
    "$sf" repose-angle "$d/liggghts_$v.csv" --axis 0,0 --sectors 4 > "$d/liggghts_$v.txt" 2>&1 || true
    rm "$d/liggghts_$v.dump" "$d/liggghts_$v.screen"
done
rm "$d/fill.data" "$d/tube.stl"
