#!/usr/bin/env python3
"""compare_reports.py A B: do two evaluate report.json files report the same?

Everything but floats (the sample answers, counts, names) must be equal; floats may
differ by float rounding, |a - b| <= 1e-4 * max(1, |a|) (docs/method.md#evaluation-on-
several-ranks: scores of W ranks against 1). Prints the largest float difference; exit 1
naming the first field that differs beyond that."""
import json
import sys


def main(path_a, path_b):
    a, b = json.load(open(path_a)), json.load(open(path_b))
    worst = [0.0, '']

    def same(x, y, at):
        if isinstance(x, dict):
            if x.keys() != y.keys():
                raise AssertionError('%s: keys %s against %s' % (at, sorted(x), sorted(y)))
            for k in x:
                if k != 'motiongpt_version':
                    same(x[k], y[k], at + '.' + k)
        elif isinstance(x, list):
            if len(x) != len(y):
                raise AssertionError('%s: %d entries against %d' % (at, len(x), len(y)))
            for i, (u, v) in enumerate(zip(x, y)):
                same(u, v, '%s[%d]' % (at, i))
        elif isinstance(x, float) or isinstance(y, float):
            d = abs(x - y) / max(1.0, abs(x))
            if d > worst[0]:
                worst[:] = [d, at]
            if d > 1e-4:
                raise AssertionError('%s: %r against %r' % (at, x, y))
        elif x != y:
            raise AssertionError('%s: %r against %r' % (at, x, y))

    try:
        same(a, b, 'report')
    except AssertionError as e:
        print('reports differ at %s' % e)
        return 1
    print('reports agree: every answer identical; largest score difference %.2g (relative, of max(1, |x|)) at %s'
          % tuple(worst))
    return 0


if __name__ == '__main__':
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
