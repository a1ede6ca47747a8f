#!/usr/bin/env python3
"""derive.py -- the expected values of the kite cases, from exact arithmetic.

For every case directory under this folder (or those named on the command
line) it reads kite.ini, computes every key of expected.txt independently of
tdv:

  incircle                 exact sign, Python fractions (every double is a
                           rational, so no rounding anywhere)
  incircle_naive           Shewchuk's incirclefast in IEEE doubles, in the
                           operation order of cgal_bridge/src/predicates.cpp
                           (Python floats round exactly like C doubles
                           without contraction, -ffp-contract=off)
  incircle_naive_flipped   the same test on the flipped kite (d, c, a; b)
  interface_length         (|ab|/2)(cot alpha + cot alpha'), cotangents as
                           exact rationals dot/|cross|, the square root in
                           60-digit decimals
  flips                    incircle > 0 (the default criterion, threshold 0)
  both_illegal_naive       incircle_naive > 0 and incircle_naive_flipped > 0
  handover.*               reference_code.md §4.3 in rationals; T_total the
                           60-digit square root of |c - d|^2

and checks expected.txt against them: |exact - expected| must be at most a
tenth of the line's tolerance (the tolerance itself is for tdv's double
evaluation).  With --print it prints the derived values instead.
Exit status 0 when every value holds.
"""
import decimal
import os
import sys
from fractions import Fraction as Fr

decimal.getcontext().prec = 60
HERE = os.path.dirname(os.path.abspath(__file__))
EDGES = ('ab', 'bc', 'ca', 'ad', 'db')


def read_ini(path):
    """The kite files' INI subset: [section], key = value, ';' comments."""
    out, section = {}, None
    for raw in open(path):
        line = raw.split(' ;')[0].split('\t;')[0].strip()
        if not line or line.startswith(';'):
            continue
        if line.startswith('['):
            section = line[1:line.index(']')]
            continue
        key, value = (s.strip() for s in line.split('=', 1))
        out[(section, key)] = [float(v) for v in value.split()]
    return out


def sign(v):
    return (v > 0) - (v < 0)


def incircle_exact(a, b, c, d):
    (ax, ay), (bx, by), (cx, cy) = [(Fr(p[0]) - Fr(d[0]), Fr(p[1]) - Fr(d[1]))
                                    for p in (a, b, c)]
    return sign((ax * ax + ay * ay) * (bx * cy - cx * by) +
                (bx * bx + by * by) * (cx * ay - ax * cy) +
                (cx * cx + cy * cy) * (ax * by - bx * ay))


def incircle_naive(a, b, c, d):
    adx = a[0] - d[0]; ady = a[1] - d[1]
    bdx = b[0] - d[0]; bdy = b[1] - d[1]
    cdx = c[0] - d[0]; cdy = c[1] - d[1]
    abdet = adx * bdy - bdx * ady
    bcdet = bdx * cdy - cdx * bdy
    cadet = cdx * ady - adx * cdy
    alift = adx * adx + ady * ady
    blift = bdx * bdx + bdy * bdy
    clift = cdx * cdx + cdy * cdy
    v = alift * bcdet + blift * cadet + clift * abdet
    return sign(v) if v == v else 0  # NaN (inf - inf) counts as 0


def cot(p, o, r):
    ux, uy = Fr(p[0]) - Fr(o[0]), Fr(p[1]) - Fr(o[1])
    vx, vy = Fr(r[0]) - Fr(o[0]), Fr(r[1]) - Fr(o[1])
    return (ux * vx + uy * vy) / abs(ux * vy - uy * vx)


def dsqrt(q):
    return (decimal.Decimal(q.numerator) / decimal.Decimal(q.denominator)).sqrt()


def dist(p, q):
    return dsqrt((Fr(p[0]) - Fr(q[0])) ** 2 + (Fr(p[1]) - Fr(q[1])) ** 2)


def dec(q):
    return decimal.Decimal(q.numerator) / decimal.Decimal(q.denominator)


def derive(ini):
    a, b, c, d = (ini[('kite', k)] for k in 'abcd')
    ends = {'ab': (a, b), 'bc': (b, c), 'ca': (c, a), 'ad': (a, d), 'db': (d, b)}
    active = {}
    for e in EDGES:
        if ('tension', e) in ini:
            total, passive = ini[('tension', e)]
            active[e] = dec(Fr(total) - Fr(passive))
        else:  # default: total = length, passive = 0
            active[e] = dist(*ends[e])
    ta = 2 * (active['bc'] + active['ca'] + active['ad'] + active['db']) / 4 \
        - (active['ab'] + active['ab']) / 2
    total = dist(c, d)
    ell = dist(a, b) / 2 * dec(cot(a, c, b) + cot(a, d, b))
    inc = incircle_exact(a, b, c, d)
    naive = incircle_naive(a, b, c, d)
    naive_flipped = incircle_naive(d, c, a, b)
    return {
        'incircle': inc, 'incircle_naive': naive,
        'incircle_naive_flipped': naive_flipped,
        'interface_length': ell, 'flips': int(inc > 0),
        'both_illegal_naive': int(naive > 0 and naive_flipped > 0),
        'handover.T_total': total, 'handover.T_active': ta,
        'handover.T_passive': total - ta,
    }


def read_expected(path):
    out = {}
    for raw in open(path):
        line = raw.split('#')[0].split()
        if not line:
            continue
        key, value, tol = line
        value = {'true': '1', 'false': '0'}.get(value, value)
        out[key] = (decimal.Decimal(value), decimal.Decimal(tol))
    return out


def main(argv):
    show = '--print' in argv
    names = [n for n in argv if n != '--print'] or sorted(
        n for n in os.listdir(HERE) if os.path.isfile(os.path.join(HERE, n, 'kite.ini')))
    failed = 0
    for name in names:
        got = derive(read_ini(os.path.join(HERE, name, 'kite.ini')))
        if show:
            print(name)
            for k, v in got.items():
                print('  %-24s %s' % (k, v if isinstance(v, int) else format(v, '.22g')))
            continue
        want = read_expected(os.path.join(HERE, name, 'expected.txt'))
        bad = 0
        for k, (v, tol) in want.items():
            ok = abs(decimal.Decimal(got[k]) - v) <= tol / 10
            bad += not ok
            if not ok:
                print('%s: %s: exact %s, expected.txt %s (tolerance %s)' % (name, k, got[k], v, tol))
        missing = set(got) - set(want)
        if missing:
            bad += 1
            print('%s: expected.txt lacks %s' % (name, ', '.join(sorted(missing))))
        print('%-28s %s' % (name, 'ok' if not bad else 'FAILED'))
        failed += bad > 0
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
