#!/usr/bin/env python3
"""Writes the binary seed corpora of the fuzz targets (fuzz/corpus/fuzz_plot3d, fuzz_cgns).

Plot3D seeds: one small grid (two 2x1x1-cell blocks that meet at x = 2, plus a one-cell block) in
each format the reader detects: ASCII, Fortran unformatted float64 and float32, raw binary float64
and float32, and the single-block Fortran variant without the block-count record.

CGNS seeds: fuzz_cgns decodes its input with FuzzedDataProvider, which takes integers from the
end of the input, one byte for a range below 256; `Fdp` encodes a list of choices that way. Each
seed describes a valid file (the order of the choices follows write_file in fuzz_cgns.cpp).
"""
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


# ---- Plot3D ----------------------------------------------------------------------------------

def box(ni, nj, nk, x0):
    """Node dims and x, y, z lists (i fastest) of a unit-spaced box starting at x = x0."""
    xs, ys, zs = [], [], []
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                xs.append(x0 + i)
                ys.append(float(j))
                zs.append(float(k))
    return (ni, nj, nk), xs + ys + zs


def record(body):
    return struct.pack('<i', len(body)) + body + struct.pack('<i', len(body))


def plot3d_seeds():
    two = [box(3, 2, 2, 0.0), box(3, 2, 2, 2.0)]
    one = [box(2, 2, 2, 0.0)]
    seeds = {}
    for name, blocks in (('two_blocks', two), ('one_cell', one)):
        text = f'{len(blocks)}\n' + ''.join('{} {} {}\n'.format(*d) for d, _ in blocks)
        text += ''.join(' '.join(repr(v) for v in c) + '\n' for _, c in blocks)
        seeds[f'{name}.xyz'] = text.encode()
        head = struct.pack('<i', len(blocks))
        dims = b''.join(struct.pack('<3i', *d) for d, _ in blocks)
        for fmt, tag in (('d', 'f64'), ('f', 'f32')):
            coords = [struct.pack(f'<{len(c)}{fmt}', *c) for _, c in blocks]
            seeds[f'{name}_fortran_{tag}.x'] = record(head) + record(dims) + b''.join(
                record(c) for c in coords)
            seeds[f'{name}_raw_{tag}.x'] = head + dims + b''.join(coords)
    d, c = one[0]
    seeds['one_cell_fortran_single.x'] = record(struct.pack('<3i', *d)) + record(
        struct.pack(f'<{len(c)}d', *c))
    return seeds


# ---- CGNS descriptions -----------------------------------------------------------------------

class Fdp:
    """Builds an input that FuzzedDataProvider decodes into the given choices."""

    def __init__(self):
        self.tail = []  # bytes in the order they are consumed (from the end of the input)

    def int(self, v, lo, hi):
        r, x, n = hi - lo, v - lo, 0
        while n < 64 and (r >> n) > 0:
            n += 8
        for shift in range(n - 8, -8, -8):
            self.tail.append((x >> shift) & 0xff)
        return self

    def bool(self, v):
        return self.int(int(v), 0, 255)

    def data(self):
        return bytes(reversed(self.tail))


FARFIELD, WALL, SYM, FAMILY_SPECIFIED = 1, 0, 2, 5  # indices into kBcTypes
VERTEX = 0                                          # index into kLocations


def cgns_description(zones_ci, nj, nk, bcs, conns, families=(), ordinals=None):
    f = Fdp()
    f.int(1, 0, 15)  # 3D base
    f.int(len(families), 0, 3)
    for bc_type in families:
        f.bool(bc_type is not None)
        if bc_type is not None:
            f.int(bc_type, 0, 7)
    nz = len(zones_ci)
    f.int(nz, 1, 3).int(nj, 1, 3).int(nk, 1, 3)
    for z, ci in enumerate(zones_ci):
        f.int(ci, 1, 3).int(-1 if ordinals is None else ordinals[z], -1, 3).int(0, 0, 3)
    f.int(len(bcs), 0, 10)
    for zone, side, bc_type, loc, fam in bcs:
        f.int(zone, 0, nz - 1).int(0, 0, 3).int(side, 0, 5).int(1, 0, 15).int(bc_type, 0, 7)
        f.bool(loc is not None)
        if loc is not None:
            f.int(loc, 0, 4)
        f.bool(fam is not None)
        if fam is not None:
            f.int(fam, 0, 2)
    f.int(len(conns), 0, 6)
    for zone, donor, *explicit in conns:
        f.int(zone, 0, nz - 1).int(donor, 0, nz).bool(not explicit)
        if explicit:  # 1-based vertex ranges on both sides and the transform
            rng, donor_rng, transform = explicit
            for r in (rng, donor_rng):
                f.int(2, 0, 3)
                for v in r:
                    f.int(v, -1, 6)
            for t in transform:
                f.int(t, -4, 4)
        # else: imax of zone onto imin of donor
    f.int(1, 0, 15)  # no general connectivity
    return f.data()


def cgns_seeds():
    box_bcs = [(0, s, FARFIELD, None, None) for s in range(6)]
    pair_bcs = [(0, s, WALL if s == 2 else FARFIELD, None, None) for s in (0, 2, 3, 4, 5)] + \
               [(1, s, SYM if s >= 4 else FARFIELD, None, None) for s in (1, 2, 3, 4, 5)]
    family_bcs = [(0, s, FAMILY_SPECIFIED, VERTEX if s == 0 else None, s % 3) for s in range(6)]
    return {
        'one_zone.bin': cgns_description([2], 2, 1, box_bcs, []),
        'two_zones_one_sided.bin': cgns_description([2, 1], 2, 1, pair_bcs, [(0, 1)],
                                                    ordinals=[1, 2]),
        'two_zones_both_sides.bin': cgns_description(
            [1, 3], 1, 2, pair_bcs,
            [(0, 1), (1, 0, (1, 1, 1, 1, 2, 3), (2, 1, 1, 2, 2, 3), (1, 2, 3))]),
        'families.bin': cgns_description([1], 1, 1, family_bcs, [],
                                         families=[WALL, FARFIELD, SYM]),
    }


def main():
    for target, seeds in (('fuzz_plot3d', plot3d_seeds()), ('fuzz_cgns', cgns_seeds())):
        d = os.path.join(HERE, 'corpus', target)
        os.makedirs(d, exist_ok=True)
        for name, data in seeds.items():
            with open(os.path.join(d, name), 'wb') as out:
                out.write(data)
        print(f'{d}: {len(seeds)} seeds', file=sys.stderr)


if __name__ == '__main__':
    main()
