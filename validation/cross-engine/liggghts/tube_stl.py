#!/usr/bin/env python3
"""The lifting tube of sandfish's repose test as an ASCII STL for LIGGGHTS.

A regular polygonal prism of `faces` sides with apothem R (the face centres at azimuth
2*pi*i/faces, as `lifting_tube_walls` in src/experiments/repose.rs), from z = 0 to z = height,
open at both ends. Units: metres.

usage: tube_stl.py RADIUS_M HEIGHT_M FACES > tube.stl
"""
import math
import sys


def main():
    radius, height, faces = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
    corner = radius / math.cos(math.pi / faces)
    out = ["solid tube"]
    for i in range(faces):
        phi = 2.0 * math.pi * i / faces
        a0, a1 = phi - math.pi / faces, phi + math.pi / faces
        p0 = (corner * math.cos(a0), corner * math.sin(a0))
        p1 = (corner * math.cos(a1), corner * math.sin(a1))
        n = (-math.cos(phi), -math.sin(phi), 0.0)
        quad = [(p0[0], p0[1], 0.0), (p1[0], p1[1], 0.0), (p1[0], p1[1], height),
                (p0[0], p0[1], height)]
        for tri in ((quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])):
            out.append(f"  facet normal {n[0]:.17g} {n[1]:.17g} {n[2]:.17g}")
            out.append("    outer loop")
            for v in tri:
                out.append(f"      vertex {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}")
            out.append("    endloop")
            out.append("  endfacet")
    out.append("endsolid tube")
    print("\n".join(out))


if __name__ == "__main__":
    main()
