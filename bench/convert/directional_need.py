#!/usr/bin/env python3
"""How many pieces a flat floor's edges need in elliptic space, by direction.

The quality benchmark's flat floors in elliptic space stay near 40% of uniform refinement's
triangles (docs/benchmarks.md). This script measures how unevenly their need depends on the
direction of an edge: at points of each floor it takes the midpoint deviation of a short edge in
18 directions (the exponential map of math.md; the distance of the ported midpoint from the great
circle through the ported ends) and from it the pieces an edge of the floor's grid-cell length
needs in its worst and in its best direction. Refinement by bisection of the input triangles
makes triangles of about the input's shape, which must meet the worst direction everywhere; a
triangle long in the best direction could be that much longer.

The floors are those of bench/convert/scenes.cpp (floor_far, floors), in world coordinates. The
uniform figure (the worst need over a floor, every cell edge cut alike) is a check against
curvify's `--refine uniform`; it can differ by one piece where a need is close to a whole number.

    python3 bench/convert/directional_need.py floors --radius 10 --tolerance 0.0099
"""
import argparse
import math

SCENES = {  # (centre, size, cells a side), as scenes.cpp builds them
    "floor_far": [((30, -1, 0), 40, 8)],
    "floors": [((0, -1, 0), 10, 2), ((30, -1, 0), 20, 4), ((-40, -1, 10), 20, 4),
               ((0, -1, 50), 20, 4), ((5, -1, -25), 10, 2)],
}


def port(x, radius):
    d = math.sqrt(sum(c * c for c in x)) / radius
    if d == 0:
        return (0.0, 0.0, 0.0, 1.0)
    s = math.sin(d) / (d * radius)
    return (x[0] * s, x[1] * s, x[2] * s, math.cos(d))


def dot(a, b):
    return sum(p * q for p, q in zip(a, b))


def deviation(a, b, radius):
    """Source units: how far the ported midpoint of a..b lies from the geodesic of its ends."""
    p, q = port(a, radius), port(b, radius)
    m = port([(u + v) / 2 for u, v in zip(a, b)], radius)
    qq = [x - dot(q, p) * y for x, y in zip(q, p)]
    e2 = [x / math.sqrt(dot(qq, qq)) for x in qq]
    in_plane = dot(m, p) ** 2 + dot(m, e2) ** 2
    return math.asin(math.sqrt(max(0.0, 1 - in_plane))) * radius


def bend(x, u, radius, eps=0.05):
    """Deviation over length squared of a short edge at x in direction u."""
    a = [x[i] - eps / 2 * u[i] for i in range(3)]
    b = [x[i] + eps / 2 * u[i] for i in range(3)]
    return deviation(a, b, radius) / eps ** 2


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", choices=sorted(SCENES))
    ap.add_argument("--radius", type=float, default=10.0)
    ap.add_argument("--tolerance", type=float, required=True, help="source units")
    ap.add_argument("--samples", type=int, default=24, help="a side, per floor")
    args = ap.parse_args()
    tol, radius, n_s = args.tolerance, args.radius, args.samples
    grid_dirs = [((1, 0, 0), 1.0), ((0, 0, 1), 1.0),
                 ((math.sqrt(0.5), 0, -math.sqrt(0.5)), math.sqrt(2))]  # scenes.cpp's diagonal
    dirs = [(math.cos(t), 0, math.sin(t)) for t in (k * math.pi / 18 for k in range(18))]
    total = 0
    for (cx, cy, cz), size, cells in SCENES[args.scene]:
        h = size / cells
        need_grid, ratio, hard, free = [], [], 0, 0
        for i in range(n_s):
            for j in range(n_s):
                x = (cx - size / 2 + (i + 0.5) * size / n_s, cy, cz - size / 2 + (j + 0.5) * size / n_s)
                need_grid.append(max(k * h * math.sqrt(bend(x, u, radius) / tol) for u, k in grid_dirs))
                b = [bend(x, u, radius) for u in dirs]
                worst, best = h * math.sqrt(max(b) / tol), h * math.sqrt(min(b) / tol)
                ratio.append(min(99.0, worst / max(best, 1e-9)))
                hard += worst >= 2
                free += worst >= 2 and best < 1
        uniform = math.ceil(max(need_grid)) ** 2 * 2 * cells * cells
        total += uniform
        ratio.sort()
        print(f"floor at ({cx}, {cz}), {size} x {size}: uniform {uniform}; pieces, worst over best "
              f"direction: median {ratio[len(ratio) // 2]:.1f}, least {ratio[0]:.1f}; where an edge in the worst "
              f"direction needs 2 or more pieces, one in the best direction needs no cut at {free / max(hard, 1):.0%} of those places")
    print(f"all: uniform {total}")


if __name__ == "__main__":
    main()
