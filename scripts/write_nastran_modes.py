#!/usr/bin/env python3
"""Writes a modal directory (docs/structure.md section 1) as the files NASTRAN gives for it.

    scripts/write_nastran_modes.py data/agard445_modes data/agard445_nastran --title "AGARD 445.6"

writes, in the output directory:
  model.bdf  the structural grid as GRID cards (small field; the ids of nodes.csv, basic system)
  modes.f06  the SOL 103 printout: the R E A L   E I G E N V A L U E S table (frequencies and
             generalised masses) and one R E A L   E I G E N V E C T O R block per mode, broken
             into pages of 50 grid points with their page headings, as MSC/NX Nastran print them
  modes.pch  the punch form of the same eigenvectors (DISP(PUNCH)): $EIGENVALUE records, one
             line of T1-T3 and one -CONT- line of R1-R3 per grid point, 80 columns with sequence
             numbers

Numbers are printed as NASTRAN prints them (1P,E13.6 in the .f06, E18.6 in the punch, exact zeros
as 0.0 in the .f06), so a modal model with at most 7 significant digits is reproduced exactly.
The reader is src/structure/nastran.cpp; tests/unit/test_structure_nastran.cpp checks that the
model read from these files equals the directory's.
"""
import argparse
import math
import os
import re

LINES_PER_PAGE = 50


def read_csv(path):
    """(comment lines, header, rows) of a file of the modal directory format."""
    comments, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith('#'):
                comments.append(s[1:])
            elif header is None:
                header = [c.strip() for c in s.split(',')]
            else:
                rows.append([c.strip() for c in s.split(',')])
    return comments, header, rows


def key(comments, name):
    for c in comments:
        m = re.search(name + r'\s*=\s*([-+0-9.eE]+)\s*(\S*)', c, re.IGNORECASE)
        if m:
            return float(m.group(1)), m.group(2).rstrip(';')
    raise SystemExit(f'missing comment key {name}')


def read_modal(d):
    _, _, rows = read_csv(os.path.join(d, 'nodes.csv'))
    nodes = [(int(r[0]), tuple(float(v) for v in r[1:4])) for r in rows]
    modes, n = [], 1
    while os.path.exists(os.path.join(d, f'mode{n}.csv')):
        comments, _, rows = read_csv(os.path.join(d, f'mode{n}.csv'))
        f, unit = key(comments, 'natural frequency')
        if unit.lower() == 'rad/s':
            f /= 2 * math.pi
        m, _ = key(comments, 'generalized mass')
        shape = {int(r[0]): tuple(float(v) for v in r[1:4]) for r in rows}
        modes.append((f, m, shape))
        n += 1
    return nodes, modes


def e13(v):
    """NASTRAN's printed real: 1P,E13.6, exact zeros as 0.0."""
    return f'{"0.0":<13}' if v == 0 else f'{v:13.6E}'


def nastran_real(s):
    """The value of a NASTRAN real field: 1.5-3 is 1.5E-3."""
    m = re.fullmatch(r'([-+]?[0-9]*\.?[0-9]*)([-+][0-9]+)', s)
    return float(m.group(1) + 'E' + m.group(2)) if m else float(s)


def field8(v):
    """A real in an 8-character small field, as many digits as fit (NASTRAN's own short form)."""
    if v == 0:
        return '0.'
    for digits in range(7, 0, -1):
        s = f'{v:.{digits}G}'
        if 'E' in s:
            mant, exp = s.split('E')
            if '.' not in mant:
                mant += '.'
            s = mant + ('-' if exp[0] == '-' else '+') + str(int(exp[1:]))
        elif '.' not in s:
            s += '.'
        if s.startswith('0.'):
            s = s[1:]
        elif s.startswith('-0.'):
            s = '-' + s[2:]
        if len(s) <= 8:
            return s
    raise SystemExit(f'{v} does not fit a small field')


def write_bdf(path, title, nodes):
    with open(path, 'w') as f:
        f.write(f'$ {title}: structural grid (GRID cards, basic coordinate system, metres)\n')
        f.write('$ written by scripts/write_nastran_modes.py from nodes.csv\n')
        f.write('BEGIN BULK\n')
        f.write('$...1..|...2...|...3...|...4...|...5...|...6...|...7...|...8...|\n')
        for nid, (x, y, z) in nodes:
            small = [field8(v) for v in (x, y, z)]
            if all(nastran_real(s) == v for s, v in zip(small, (x, y, z))):
                f.write(f'{"GRID":<8}{nid:<8}{"":8}' + ''.join(f'{s:<8}' for s in small) + '\n')
            else:  # large field (16 characters, two lines) where 8 lose digits
                f.write(f'{"GRID*":<8}{nid:<16}{"":16}{x!r:<16}{y!r:<16}{"*":<8}\n')
                f.write(f'{"*":<8}{z!r:<16}\n')
        f.write('ENDDATA\n')


def write_f06(path, title, nodes, modes):
    page = [0]
    out = []

    def heading(subtitle=True):
        page[0] += 1
        out.append(f'1    {title:<60}DECEMBER  17, 2026  MSC Nastran  1/ 1/26   PAGE {page[0]:>5}')
        out.append('     SOL 103 NORMAL MODES' if subtitle else ' ')
        out.append('0' + ' ' * 108 + 'SUBCASE 1')

    heading()
    out.append(' ')
    out.append(' ' * 46 + 'R E A L   E I G E N V A L U E S')
    out.append('   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES'
               '            GENERALIZED         GENERALIZED')
    out.append('    NO.       ORDER                                                          '
               '             MASS              STIFFNESS')
    for k, (fr, m, _) in enumerate(modes, 1):
        w = 2 * math.pi * fr
        out.append(f'    {k:>5}     {k:>5}        {w * w:13.6E}       {w:13.6E}       '
                   f'{fr:13.6E}       {m:13.6E}       {m * w * w:13.6E}')
    for k, (fr, m, shape) in enumerate(modes, 1):
        w = 2 * math.pi * fr
        for start in range(0, len(nodes), LINES_PER_PAGE):
            heading()
            out.append(f'      EIGENVALUE = {w * w:13.6E}')
            out.append(f'          CYCLES = {fr:13.6E}         R E A L   E I G E N V E C T O R'
                       f'   N O .{k:>11}')
            out.append(' ')
            out.append('      POINT ID.   TYPE          T1             T2             T3'
                       '             R1             R2             R3')
            for nid, _ in nodes[start:start + LINES_PER_PAGE]:
                u = shape[nid]
                out.append(f'      {nid:>8}      G    ' + '  '.join(e13(v) for v in u + (0, 0, 0)))
    heading()
    out.append(' ' * 45 + '* * * *  END OF JOB  * * * *')
    with open(path, 'w') as f:
        f.write('\n'.join(out) + '\n')


def write_pch(path, title, nodes, modes):
    lines = []

    def card(text):
        lines.append(f'{text:<72}{len(lines) + 1:>8}')

    for k, (fr, _, shape) in enumerate(modes, 1):
        w = 2 * math.pi * fr
        card(f'$TITLE   = {title}')
        card('$SUBTITLE= SOL 103 NORMAL MODES')
        card('$LABEL   =')
        card('$EIGENVECTOR')
        card('$REAL OUTPUT')
        card('$SUBCASE ID =           1')
        card(f'$EIGENVALUE = {w * w:15.7E}  MODE = {k:>5}')
        for nid, _ in nodes:
            t = shape[nid]
            card(f'{nid:>10}       G' + ''.join(f'{v:18.6E}' for v in t))
            card(f'{"-CONT-":<18}' + ''.join(f'{v:18.6E}' for v in (0.0, 0.0, 0.0)))
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('modal_dir')
    p.add_argument('out_dir')
    p.add_argument('--title', default='STILLGRID MODAL MODEL')
    a = p.parse_args()
    nodes, modes = read_modal(a.modal_dir)
    os.makedirs(a.out_dir, exist_ok=True)
    write_bdf(os.path.join(a.out_dir, 'model.bdf'), a.title, nodes)
    write_f06(os.path.join(a.out_dir, 'modes.f06'), a.title, nodes, modes)
    write_pch(os.path.join(a.out_dir, 'modes.pch'), a.title, nodes, modes)


if __name__ == '__main__':
    main()
