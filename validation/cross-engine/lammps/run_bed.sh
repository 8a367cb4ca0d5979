#!/bin/sh
# Times LAMMPS on the sandfish bench beds (README.md).
# Usage: run_bed.sh BEDS_DIR OUT_DIR ["N ..."] ["off on"]
# BEDS_DIR holds bed_<N>_jkr_<on|off>.data from `sandfish bench --export-lammps BEDS_DIR`.
# Prints one row per bed: N, jkr, steps, loop wall s, %CPU, CPU us/particle-step, 2C/N at start.
set -e
export OMP_NUM_THREADS=1
beds=$1; out=$2; here=$(dirname "$0")
mkdir -p "$out"
w=0.022299001033038324            # base-bed width (m), first line of base_bed_jkr_*.csv
ewall=79.97637828489476e6         # wall modulus giving E*_pw (README, "wall modulus")
for n in ${3:-2000 20000 200000}; do
  case $n in 2000) lx=$w; ly=$w; steps=5000;; 20000) lx=$(echo "5*$w" | bc -l); ly=$(echo "2*$w" | bc -l); steps=500;;
             200000) lx=$(echo "10*$w" | bc -l); ly=$lx; steps=100;; esac
  for jkr in ${4:-off on}; do
    f="$beds/bed_${n}_jkr_${jkr}.data"; [ -f "$f" ] || continue
    j=0; [ $jkr = on ] && j=1
    log="$out/lammps_bed_${n}_jkr_${jkr}.log"
    nice lmp -in "$here/in.bed" -var data "$f" -var jkr $j -var lx $lx -var ly $ly \
      -var ewall $ewall -var steps $steps -log none -screen "$log"
    awk -v n=$n -v jkr=$jkr -v steps=$steps '
      /^Step/ {hdr=1; next} hdr && NF==4 && $1==0 {nc=$4; hdr=0}
      /^Loop time/ {loop=$4} /% CPU use/ {cpu=$1+0}
      END {printf "| %d | %s | %d | %.3f | %.1f | %.3f | %.2f |\n", n, jkr, steps, loop, cpu, loop*cpu/100*1e6/(n*steps), nc/n}' "$log"
  done
done
