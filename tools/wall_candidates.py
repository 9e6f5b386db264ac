"""How many of a fluid particle's wall candidates are pairs, for the wall grid's cell shape
(docs/performance.md, "Why terrain pairs cost more than the box's").

A model of the terrain's boundary: the column lattice (spacing dp) of a planar bed at `--slope`
degrees, `--layers` deep, binned as the solver's wall grid bins it (core/neighbour_search.hpp):
cells one support wide along x, each cut into x slices (the mean points per cell rounded down to
a power of two, at most 16); rows along x through the cells of the stencil, each cut to the
chord of the support sphere through the row's (y, z) cell box. Fluid particles sit 0.4-2.5 dp
above the bed. `--split-z` and `--split-y` divide the cells across x (a finer grid of rows);
the stencil then reaches as many sub-cells. Prints, per cell shape: the share of candidates
that are pairs, the pairs per block of `--lanes` lanes (each row's range a whole number of
blocks), blocks and ranges per pair. Pure Python, no dependencies:
python3 tools/wall_candidates.py --slope 25 [--lanes 16]
"""
import argparse
import math
import random


def lattice(slope_deg, layers, n=40):
    t = math.tan(math.radians(slope_deg))
    depth = layers / math.cos(math.radians(slope_deg))
    pts = []
    for i in range(-n, n):
        for j in range(-n, n):
            for k in range(-60, 40):
                d = k - i * t  # below the bed, vertically
                if -depth < d <= 0:
                    pts.append((float(i), float(j), float(k)))
    return pts, t


def measure(pts, t, r, split_z, split_y, lanes, trials, rnd):
    cx, cy, cz = r, r / split_y, r / split_z
    off = [rnd.uniform(0, r) for _ in range(3)]
    cells = {}
    for p in pts:
        key = (math.floor((p[0] - off[0]) / cx), math.floor((p[1] - off[1]) / cy), math.floor((p[2] - off[2]) / cz))
        cells.setdefault(key, []).append(p)
    mean = len(pts) / len(cells)
    nb = 1
    while 2 * nb <= min(16, mean):
        nb *= 2
    ws = cx / nb
    cand = pairs = blocks = ranges = 0
    for _ in range(trials):
        a = rnd.uniform(0.4, 2.5)
        px, py = rnd.uniform(-10, 10), rnd.uniform(-10, 10)
        pz = px * t + a / math.cos(math.atan(t))
        kx, ky, kz = (math.floor((px - off[0]) / cx), math.floor((py - off[1]) / cy), math.floor((pz - off[2]) / cz))
        for dy in range(-split_y, split_y + 1):
            for dz in range(-split_z, split_z + 1):
                yy, zz = ky + dy, kz + dz
                ylo, zlo = off[1] + yy * cy, off[2] + zz * cz
                gy = max(0.0, ylo - py, py - ylo - cy)
                gz = max(0.0, zlo - pz, pz - zlo - cz)
                c2 = r * r - gy * gy - gz * gz
                if c2 <= 0:
                    continue
                reach = math.sqrt(c2)
                row = []
                for dx in (-1, 0, 1):
                    x0 = off[0] + (kx + dx) * cx
                    lo, hi = math.floor((px - reach - x0) / ws), math.floor((px + reach - x0) / ws)
                    for p in cells.get((kx + dx, yy, zz), ()):
                        if lo <= math.floor((p[0] - x0) / ws) <= hi:
                            row.append(p)
                if not row:
                    continue
                ranges += 1
                cand += len(row)
                pairs += sum((p[0] - px) ** 2 + (p[1] - py) ** 2 + (p[2] - pz) ** 2 < r * r for p in row)
                blocks += -(-len(row) // lanes)
    return cand, pairs, blocks, ranges


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slope", type=float, default=25.0)
    ap.add_argument("--layers", type=int, default=6)
    ap.add_argument("--support", type=float, default=3.46, help="kernel support in dp (2h, h = 1.73 dp)")
    ap.add_argument("--lanes", type=int, default=16)
    ap.add_argument("--trials", type=int, default=400)
    args = ap.parse_args()
    pts, t = lattice(args.slope, args.layers)
    print(f"slope {args.slope} deg, {args.layers} layers, support {args.support} dp, {args.lanes} lanes")
    print("split z x y | pairs/candidates | pairs/block | blocks/pair | ranges/pair")
    for sz, sy in [(1, 1), (2, 1), (2, 2), (3, 1), (4, 1)]:
        cand, pairs, blocks, ranges = measure(pts, t, args.support, sz, sy, args.lanes, args.trials, random.Random(1))
        print(f"{sz} x {sy}       | {pairs / cand:.3f}            | {pairs / blocks:.2f}        | {blocks / pairs:.3f}       | {ranges / pairs:.3f}")


if __name__ == "__main__":
    main()
