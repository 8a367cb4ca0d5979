#!/bin/sh
# LIGGGHTS cdt (mu_r as given) on a case folder that run_case.sh filled, started from the settled
# fill of one of its sandfish runs, with or without the re-settle: checks of the start state.
# usage: liggghts_from.sh SANDFISH CASE_DIR/seedN A,B,C,D,E,F,G,H,J,K SOURCE RESETTLE NAME [ROLLING]
#   SOURCE: sandfish_explicit or sandfish_relative_spin (whose fill.csv is imported)
#   RESETTLE: 1 (as run_case.sh) or 0 (lift at once); NAME: the variant written (NAME.txt, ...)
#   ROLLING: LIGGGHTS's rolling_friction model, cdt (default) or epsd2 (the rolling spring)
set -eu
sf=$1; d=$2; set=$3; source=$4; resettle=$5; name=$6; rolling=${7:-cdt}
here=$(cd "$(dirname "$0")" && pwd)
IFS=, read -r A B C D E F G H J K <<EOT
$set
EOT
dt=$(sed -n 's/.*dt = \([0-9.e+-]*\) s.*/\1/p' "$d/$source.txt" | head -1)
nu=$(python3 -c "print(min(float('$A'), 0.499))")
ysoil=$(python3 -c "print(2.0*float('$C')*1e6*(1.0+$nu))")
python3 "$here/fill_to_data.py" "$d/$source/fill.csv" "$B" 0.2 0.15 > "$d/$name.data"
python3 "$here/tube_stl.py" 0.025 0.055 24 > "$d/$name.stl"
liggghts -in "$here/in.repose" -var rolling "$rolling" -var resettle "$resettle" -var data "$d/$name.data" \
    -var tube "$d/$name.stl" -var dt "$dt" -var ysoil "$ysoil" -var nu "$nu" -var epp "$D" \
    -var epw "$G" -var mupp "$E" -var mupw "$H" -var mrpp "$F" -var mrpw "$J" \
    -var out "$d/$name.dump" -log "$d/$name.log" -screen "$d/$name.screen"
python3 "$here/dump_to_csv.py" "$d/$name.dump" > "$d/$name.csv"
"$sf" repose-angle "$d/$name.csv" --axis 0,0 --sectors 4 > "$d/$name.txt" 2>&1 || true
rm "$d/$name.data" "$d/$name.stl" "$d/$name.dump" "$d/$name.screen"
