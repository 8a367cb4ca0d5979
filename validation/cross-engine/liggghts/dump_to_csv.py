#!/usr/bin/env python3
"""The last frame of a LIGGGHTS `dump custom ... x y z radius` file as a sandfish pile file
(x,y,z,radius in m), the input of `sandfish repose-angle`.

usage: dump_to_csv.py final.dump > pile.csv
"""
import sys


def main():
    lines = open(sys.argv[1]).read().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")]
    if not starts:
        sys.exit(f"{sys.argv[1]}: no ITEM: ATOMS frame")
    start = starts[-1]
    count = int(lines[start - 5])  # ITEM: NUMBER OF ATOMS, then 4 box lines
    rows = lines[start + 1:start + 1 + count]
    print("x,y,z,radius")
    for row in rows:
        print(",".join(row.split()))


if __name__ == "__main__":
    main()
