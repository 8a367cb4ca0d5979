#!/bin/sh
# Self-cost Ir per function from a callgrind output file, inlined source lines summed into the
# function they were inlined into: cg_top.sh callgrind.out [rows]
callgrind_annotate --threshold=100 --auto=no "$1" 2>/dev/null | awk '
  /file:function/ {on=1; next}
  on && /^-+$/ {next}
  on && NF==0 {exit}
  on && /^ *[0-9,]+ \(/ {
    ir=$1; gsub(",", "", ir); f=$0; sub(/^[^)]*\) +/, "", f); sub(/^[^:]*:/, "", f); sub(/ \[.*$/, "", f)
    tot[f]+=ir; all+=ir }
  END { for (f in tot) printf "%6.2f%%  %s\n", 100*tot[f]/all, f }' | sort -rn | head -n "${2:-12}"
