#!/usr/bin/env python3
"""Tabulates the cross-check: the angle, pile height and cost of every case, seed and variant.

usage: summarize.py GRID_DIR [OLD_RESULTS.csv] > results.csv
    (GRID_DIR/<case>/seed<N>/<variant>.txt)

With OLD_RESULTS.csv, a variant's three columns are taken from GRID_DIR for the case-seed pairs
that have its report there and kept from OLD_RESULTS.csv otherwise: re-running some variants
(`sandfish_case.sh ... relative_spin rvd`) updates them without re-running the rest.
"""
import csv
import os
import re
import sys

VARIANTS = [
    "sandfish_constraint",
    "sandfish_explicit",
    "sandfish_relative_spin",
    "sandfish_rvd",
    "sandfish_relative_spin_spring",
    "sandfish_liggghts_epsd2",
    "liggghts_as_given",
    "liggghts_arm_x2",
    "liggghts_no_resettle",
    "liggghts_relative_spin_fill",
    "liggghts_epsd2",
]


def angle_of(path):
    """(angle in degrees or NaN, pile height in mm or NaN) from a sandfish report."""
    if not os.path.exists(path):
        return "nan", "nan"
    text = open(path).read()
    m = re.search(r"Angle of repose: \*\*([0-9.]+)°\*\*.*?pile height ([0-9.]+) mm", text)
    if m:
        return m.group(1), m.group(2)
    return "nan", "nan"


def cost_of(d, variant):
    """Microseconds per particle-step of a run (NaN when not found): sandfish's own report, or
    LIGGGHTS's summed `Loop time` lines over their steps and atoms."""
    if variant.startswith("sandfish"):
        path = os.path.join(d, variant + ".txt")
        m = os.path.exists(path) and re.search(r"\(([0-9.]+) µs per particle-step\)", open(path).read())
        return m.group(1) if m else "nan"
    path = os.path.join(d, variant + ".log")
    if not os.path.exists(path):
        return "nan"
    seconds, particle_steps = 0.0, 0
    for m in re.finditer(r"Loop time of ([0-9.e+-]+) on 1 procs for (\d+) steps with (\d+) atoms",
                         open(path).read()):
        seconds += float(m.group(1))
        particle_steps += int(m.group(2)) * int(m.group(3))
    return f"{seconds * 1e6 / particle_steps:.3f}" if particle_steps else "nan"


def main():
    grid = sys.argv[1]
    old = {}
    if len(sys.argv) > 2:
        with open(sys.argv[2]) as f:
            for row in csv.DictReader(f):
                old[(row["case"], row["seed"])] = row
    columns = lambda suffix: [f"{v}_{suffix}" for v in VARIANTS]
    header = ["case", "seed"] + columns("deg") + columns("height_mm") + columns("us_per_particle_step")
    print(",".join(header))
    keys = set(old)
    for case in os.listdir(grid):
        for seed_dir in os.listdir(os.path.join(grid, case)):
            keys.add((case, seed_dir.removeprefix("seed")))
    for case, seed in sorted(keys):
        d = os.path.join(grid, case, "seed" + seed)
        row = {"case": case, "seed": seed}
        for v in VARIANTS:
            if os.path.exists(os.path.join(d, v + ".txt")) or os.path.exists(os.path.join(d, v + ".log")):
                row[f"{v}_deg"], row[f"{v}_height_mm"] = angle_of(os.path.join(d, v + ".txt"))
                row[f"{v}_us_per_particle_step"] = cost_of(d, v)
            else:
                previous = old.get((case, seed), {})
                for c in (f"{v}_deg", f"{v}_height_mm", f"{v}_us_per_particle_step"):
                    row[c] = previous.get(c, "nan")
        print(",".join(row[c] for c in header))


if __name__ == "__main__":
    main()
