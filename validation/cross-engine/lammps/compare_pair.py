#!/usr/bin/env python3
"""Summarise the two-sphere cross-checks (validation/cross-engine/lammps/README.md).

Usage: compare_pair.py impact SANDFISH_CSV LAMMPS_SCREEN
       compare_pair.py pulloff SANDFISH_CSV LAMMPS_SCREEN
LAMMPS_SCREEN is the screen output of in.impact / in.pulloff (thermo: step time a b).
"""
import sys


def lammps_rows(path):
    rows = []
    for line in open(path):
        f = line.split()
        if len(f) == 4:
            try:
                rows.append((int(f[0]), float(f[1]), float(f[2]), float(f[3])))
            except ValueError:
                pass
    # The second run of in.pulloff repeats its first step; keep the last of each step.
    last = {}
    for r in rows:
        last[(r[1])] = r
    return [r[1:] for r in sorted(last.values(), key=lambda r: r[1])]


def sandfish_rows(path):
    lines = open(path).read().split("\n")[1:]
    return [tuple(map(float, l.split(","))) for l in lines if l]


def impact(rows, dt):
    touching = [r for r in rows if r[1] > 0.0]
    return {
        "max overlap (um)": max(r[1] for r in rows) * 1e6,
        "contact duration (us)": len(touching) * dt * 1e6,
        "rebound relative speed (m/s)": rows[-1][2],
        "restitution": rows[-1][2] / 1.0,
    }


def pulloff(rows):
    return {
        "max tensile force (mN)": -min(r[2] for r in rows) * 1e3,
        "overlap at first attraction on approach (um)": next(r[1] for r in rows if r[2] != 0.0) * 1e6,
        "force at first touch on approach (mN)": next(r[2] for r in rows if r[2] != 0.0) * 1e3,
        "overlap at break on retreat (um)": min(r[1] for r in rows if r[2] != 0.0) * 1e6,
        "force at the turn, 2 um overlap (mN)": max(rows, key=lambda r: r[1])[2] * 1e3,
    }


def main():
    case, sf, lmp = sys.argv[1:4]
    a, b = sandfish_rows(sf), lammps_rows(lmp)
    if case == "impact":
        sa, sb = impact(a, 1.709e-7), impact(b, 1.709e-7)
    else:
        sa, sb = pulloff(a), pulloff(b)
    print(f"| {case} | sandfish | LAMMPS | difference |")
    print("|---|---|---|---|")
    for k in sa:
        d = (sb[k] - sa[k]) / abs(sa[k]) * 100 if sa[k] != 0 else float("nan")
        print(f"| {k} | {sa[k]:.4g} | {sb[k]:.4g} | {d:+.2f} % |")


main()
