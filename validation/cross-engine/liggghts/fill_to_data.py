#!/usr/bin/env python3
"""sandfish's settled fill (fill.csv: x,y,z,radius in m) as a LIGGGHTS data file.

atom_style granular: `id type diameter density x y z`; every sphere is type 1 (soil) of the
given density; the box is +-HALF in x and y and -0.005 .. TOP in z (m).

usage: fill_to_data.py fill.csv DENSITY_KG_M3 HALF_M TOP_M > fill.data
"""
import csv
import sys


def main():
    path, density, half, top = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    with open(path) as f:
        rows = [r for r in csv.DictReader(f)]
    print("sandfish settled repose fill")
    print()
    print(f"{len(rows)} atoms")
    print("2 atom types")
    print()
    print(f"{-half:.17g} {half:.17g} xlo xhi")
    print(f"{-half:.17g} {half:.17g} ylo yhi")
    print(f"-0.005 {top:.17g} zlo zhi")
    print()
    print("Atoms")
    print()
    for i, r in enumerate(rows, start=1):
        d = 2.0 * float(r["radius"])
        print(f"{i} 1 {d:.17g} {density:.17g} {float(r['x']):.17g} {float(r['y']):.17g} {float(r['z']):.17g}")


if __name__ == "__main__":
    main()
