#!/usr/bin/env python3
"""Traces the contact chain through a guard-stopped grain in a swing VTK frame (numpy only).

Reads a `swing_particles_STEP.vtk` and `swing_tool_STEP.vtk` pair written by
`sandfish tools --vtk-dir`, finds the frame's spheres nearest the two centres that the stop
message names (the frame precedes the stop, so they have moved by up to a few mm), lists the
small grain's contacts, then follows the deepest contact away from it in -y and +y until a
grain touches a side wall (y = 0 or y = WIDTH), the body's surface, or the chain's overlaps fall
below 20 um. The pinched pair itself may press on the body, so body contact ends a chain only
from its second link on.

usage: pinch_chain.py PARTICLES.vtk TOOL.vtk  LARGE_X,Y,Z,R  SMALL_X,Y,Z,R  WIDTH   (m)
"""
import sys

import numpy as np


def section(lines, head):
    return next(k for k, l in enumerate(lines) if l.startswith(head))


def read_particles(path):
    lines = open(path).read().split("\n")
    i = section(lines, "POINTS")
    n = int(lines[i].split()[1])
    pos = np.array([[float(x) for x in lines[i + 1 + j].split()] for j in range(n)])
    k = section(lines, "SCALARS radius_m")
    rad = np.array([float(lines[k + 2 + j]) for j in range(n)])
    k = section(lines, "VECTORS velocity_m_s")
    vel = np.array([[float(x) for x in lines[k + 1 + j].split()] for j in range(n)])
    return pos, rad, vel


def read_tool(path):
    lines = open(path).read().split("\n")
    i = section(lines, "POINTS")
    n = int(lines[i].split()[1])
    pts = np.array([[float(x) for x in lines[i + 1 + j].split()] for j in range(n)])
    k = section(lines, "POLYGONS")
    m = int(lines[k].split()[1])
    tris = np.array([[int(x) for x in lines[k + 1 + j].split()[1:]] for j in range(m)])
    return pts, tris


def closest_on_triangle(p, a, b, c):
    """Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = ab @ ap, ac @ ap
    if d1 <= 0 and d2 <= 0:
        return a
    bp = p - b
    d3, d4 = ab @ bp, ac @ bp
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return a + ab * (d1 / (d1 - d3))
    cp = p - c
    d5, d6 = ab @ cp, ac @ cp
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return a + ac * (d2 / (d2 - d6))
    va = d3 * d6 - d5 * d4
    if va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))
    denom = 1.0 / (va + vb + vc)
    return a + ab * (vb * denom) + ac * (vc * denom)


def main():
    pos, rad, vel = read_particles(sys.argv[1])
    pts, tris = read_tool(sys.argv[2])
    named = [np.array([float(x) for x in arg.split(",")]) for arg in sys.argv[3:5]]
    width = float(sys.argv[5])

    def nearest(target):
        same = np.where(np.abs(rad - target[3]) < 1e-9)[0]
        return same[np.argmin(np.linalg.norm(pos[same] - target[:3], axis=1))]

    def overlaps(j):
        ov = rad + rad[j] - np.linalg.norm(pos - pos[j], axis=1)
        ov[j] = -1.0
        return ov

    def body_gap(j):
        return min(np.linalg.norm(pos[j] - closest_on_triangle(pos[j], *pts[t])) for t in tris) - rad[j]

    large, small = nearest(named[0]), nearest(named[1])
    for j, t in ((large, named[0]), (small, named[1])):
        print(f"sphere {j}: r {rad[j] * 1e3:.1f} mm at {np.round(pos[j] * 1e3, 2)} mm, "
              f"{np.linalg.norm(pos[j] - t[:3]) * 1e3:.2f} mm from the stop position, v {np.round(vel[j], 3)} m/s, "
              f"gap to body {body_gap(j) * 1e3:.2f} mm")
    ov = overlaps(small)
    for k in np.argsort(-ov):
        if ov[k] <= 0:
            break
        print(f"  contact of {small}: sphere {k}, r {rad[k] * 1e3:.1f} mm, overlap {ov[k] * 1e6:.0f} um, "
              f"at {np.round((pos[k] - pos[small]) * 1e3, 2)} mm from it")
    n = pos[small] - pos[large]
    n /= np.linalg.norm(n)
    print(f"pair closing at {-(vel[small] - vel[large]) @ n:.4f} m/s")
    for sign, name in ((-1, "-y"), (1, "+y")):
        j, path = small, [small]
        while True:
            ov = overlaps(j)
            ahead = [k for k in np.where(ov > 0)[0] if sign * (pos[k][1] - pos[j][1]) > 0 and k not in path]
            if not ahead:
                print(f"{name}: chain ends at {j}")
                break
            k = max(ahead, key=lambda k: ov[k])
            path.append(k)
            wall = min(pos[k][1] - rad[k], width - pos[k][1] - rad[k])
            gap = body_gap(k)
            print(f"{name}: {j} -> {k}, overlap {ov[k] * 1e6:.0f} um, r {rad[k] * 1e3:.1f} mm, at "
                  f"{np.round(pos[k] * 1e3, 1)} mm, v_y {vel[k][1]:+.3f} m/s, gap to body {gap * 1e3:.2f} mm, "
                  f"to the nearer side wall {wall * 1e3:.2f} mm")
            j = k
            if wall < 0 or (gap < 0 and len(path) > 2) or ov[k] < 20e-6:
                break


if __name__ == "__main__":
    main()
