#!/usr/bin/env python3
"""Whether two stillgrid output trees hold the same bits apart from their timing: a check that a
refactoring, another thread or rank count, or another build computes exactly what it did.

Usage:
    same_bits.py DIR_A DIR_B

DIR_A and DIR_B are output directories of `stillgrid run`, `flutter`, `boundary` or `rom` (their
sub-directories are walked). Every file of DIR_A must be in DIR_B and
    *.csv           equal, cell for cell as text, without the columns whose name holds "seconds"
    *.json          equal without the keys that hold "seconds", "elapsed" or "identity" (a
                    sweep's run identity names the executable's size and time)
    checkpoint.bin  equal byte for byte once its `seconds` fields are zeroed (the layout of
                    src/io/checkpoint.cpp, version 2; another version is compared whole)
    *.cgns          equal data (`cgnsdiff -d`)
    *.log, *.png    not compared (progress lines with times, pids; plots)
    anything else   equal byte for byte.
Run both into the same output path in turn (a checkpoint holds the case's settings, which
include the output directory), e.g.
    A/stillgrid run CASE -q -o /tmp/out && mv /tmp/out /tmp/a
    B/stillgrid run CASE -q -o /tmp/out && mv /tmp/out /tmp/b && same_bits.py /tmp/a /tmp/b
Prints each file that differs and a count; exit status 1 if any differs.
"""
import csv
import filecmp
import json
import os
import struct
import subprocess
import sys

NVAR = 5  # conserved variables per cell (solver/field.hpp)


def strip_timing(o):
    if isinstance(o, dict):
        return {k: strip_timing(v) for k, v in o.items()
                if not any(t in k for t in ("seconds", "elapsed", "identity"))}
    if isinstance(o, list):
        return [strip_timing(v) for v in o]
    return o


def csv_rows(path):
    rows = list(csv.reader(open(path)))
    if not rows:
        return rows
    keep = [i for i, h in enumerate(rows[0]) if "seconds" not in h]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def checkpoint_without_seconds(path):
    """The payload of a version-2 checkpoint with every `seconds` field zeroed; None when the
    file is not one (then it is compared whole)."""
    data = open(path, "rb").read()
    if data[:8] != b"SGCHKPT\n" or struct.unpack_from("<I", data, 8)[0] != 2:
        return None
    d = data[32:]
    out = bytearray(d)
    p = 0

    def u64():
        nonlocal p
        v = struct.unpack_from("<Q", d, p)[0]
        p += 8
        return v

    def skip(n):
        nonlocal p
        p += n

    def seconds():
        nonlocal p
        out[p:p + 8] = bytes(8)
        p += 8

    def reals():
        skip(8 * u64())

    forces = 8 * 10  # force, moment, CL, CD, CY, CM
    try:
        skip(u64())  # settings
        skip(8)  # grid hash
        skip(12 * u64())  # cells per block
        for _ in range(u64()):
            for _ in range(NVAR):
                reals()
        skip(8)  # circulation
        for _ in range(u64()):  # steady history
            skip(4 + 8 + 8 + forces)
            seconds()
        skip(1 + 8 + 4)  # converged, drop, cycles
        seconds()
        skip(8)  # first residual
        unsteady = d[p]
        skip(1)
        if unsteady:
            skip(4)  # step
            for _ in range(u64()):  # Wn, Wnm1, Vn, Vnm1, dV per block
                for _ in range(2 * NVAR + 2 + 3):
                    reals()
            for _ in range(u64()):  # moving-grid nodes per block
                skip(24 * u64())
            for _ in range(u64()):  # step records
                skip(4 + 3 * 8 + forces + 4 + 8)
                seconds()
                reals()
            skip(4 + 1)  # periods, periodic
            for _ in range(u64()):  # harmonics' points: x, normal, cp, patch
                skip(7 * 8)
                skip(u64())
            for _ in range(7):  # mean, re, im, their sums, the structure
                reals()
    except struct.error:
        return None
    return bytes(out) if p == len(d) else None


def same(pa, pb):
    name = os.path.basename(pa)
    if name.endswith((".log", ".png")):
        return True
    if name.endswith(".csv"):
        return csv_rows(pa) == csv_rows(pb)
    if name.endswith(".json"):
        return strip_timing(json.load(open(pa))) == strip_timing(json.load(open(pb)))
    if name.endswith(".cgns"):
        r = subprocess.run(["cgnsdiff", "-d", pa, pb], capture_output=True, text=True)
        return r.returncode == 0 and not r.stdout.strip()
    if name == "checkpoint.bin":
        a, b = checkpoint_without_seconds(pa), checkpoint_without_seconds(pb)
        if a is not None and b is not None:
            return a == b
    return filecmp.cmp(pa, pb, shallow=False)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = sys.argv[1:]
    n = bad = 0
    for root, _, files in os.walk(a):
        for f in sorted(files):
            pa = os.path.join(root, f)
            pb = os.path.join(b, os.path.relpath(pa, a))
            n += 1
            if not os.path.exists(pb):
                print(f"missing: {pb}")
                bad += 1
            elif not same(pa, pb):
                print(f"differs: {os.path.relpath(pa, a)}")
                bad += 1
    print(f"{n} files, {bad} differ")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
