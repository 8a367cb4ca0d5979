#!/usr/bin/env python3
"""Where a pile's kinetic energy is: translation or rotation, on the plate or in the pile, twist
about the vertical or not. Reads a sandfish `pile.vtk` (legacy ASCII: POINTS, radius_m,
velocity_m_s, angular_velocity_rad_s) and the solids density (kg/m³, factor B of the run).

    python3 energy_breakdown.py PILE.vtk DENSITY_KG_M3

A grain "on the plate" has its centre below 1.05 radii (it touches the plate z = 0). The rms
speed is the rest criterion's, sqrt(2 E_k / M) (docs/repose.md, "Phases and criteria").
"""
import sys

import numpy as np


def read_vtk(path):
    lines = open(path).read().split("\n")

    def start(prefix):
        return next(k for k, l in enumerate(lines) if l.startswith(prefix))

    def vectors(first, n):
        values, k = [], first
        while len(values) < 3 * n:
            values += [float(x) for x in lines[k].split()]
            k += 1
        return np.array(values).reshape(n, 3)

    p = start("POINTS")
    n = int(lines[p].split()[1])
    r = start("SCALARS radius_m")  # followed by LOOKUP_TABLE, then one value per line
    radius = np.array([float(lines[r + 2 + m]) for m in range(n)])
    return (
        vectors(p + 1, n),
        radius,
        vectors(start("VECTORS velocity_m_s") + 1, n),
        vectors(start("VECTORS angular_velocity_rad_s") + 1, n),
    )


def main():
    position, radius, velocity, spin = read_vtk(sys.argv[1])
    density = float(sys.argv[2])
    mass = density * 4.0 / 3.0 * np.pi * radius**3
    inertia = 0.4 * mass * radius**2
    e_trans = 0.5 * mass * (velocity**2).sum(axis=1)
    e_rot = 0.5 * inertia * (spin**2).sum(axis=1)
    e_twist = 0.5 * inertia * spin[:, 2] ** 2
    total_mass = mass.sum()
    e_all = e_trans.sum() + e_rot.sum()
    on_plate = position[:, 2] < 1.05 * radius
    print(f"spheres {len(radius)}, on the plate {on_plate.sum()}")
    print(f"rms speed (criterion) {np.sqrt(2 * e_all / total_mass):.3e} m/s, "
          f"translational only {np.sqrt(2 * e_trans.sum() / total_mass):.3e} m/s")
    print(f"rotation's share of E_k {e_rot.sum() / e_all:.6f}")
    if e_rot.sum() > 0:
        print(f"share of the rotational energy in grains on the plate "
              f"{e_rot[on_plate].sum() / e_rot.sum():.6f}; of theirs about the vertical "
              f"{e_twist[on_plate].sum() / max(e_rot[on_plate].sum(), 1e-300):.6f}")
    print(f"grains on the plate spinning about the vertical above 1 rad/s: "
          f"{(on_plate & (np.abs(spin[:, 2]) > 1.0)).sum()}, fastest {np.abs(spin[on_plate, 2]).max():.1f} rad/s")
    print("the ten most energetic grains: radial distance (mm), z (mm), radius (mm), speed (m/s), "
          "spin (rad/s), share of E_k")
    axis_distance = np.hypot(position[:, 0], position[:, 1])
    for k in np.argsort(-(e_trans + e_rot))[:10]:
        print(f"  {axis_distance[k] * 1e3:6.1f} {position[k, 2] * 1e3:6.2f} {radius[k] * 1e3:5.2f} "
              f"{np.linalg.norm(velocity[k]):.2e} {np.round(spin[k], 1)} "
              f"{(e_trans[k] + e_rot[k]) / e_all:.3f}")


if __name__ == "__main__":
    main()
