#!/usr/bin/env python3
"""Inclusive instructions (Ir) and call counts of functions in a callgrind output file.

Usage: scripts/callgrind_stages.py CALLGRIND.OUT REGEX...
For each regular expression, the (at most four) matching functions with the most inclusive
instructions: total Ir, share of the whole run, calls, Ir per call. Used for the stage table of
docs/PERFORMANCE.md; instruction counts do not move with the machine's load, unlike wall time.
A function's inclusive cost is summed over its call sites, so a recursive one is over-counted.
"""
import re, sys, collections

def parse(path):
    names = {}          # id -> name (callgrind name compression)
    calls = collections.Counter()
    incl = collections.Counter()
    total = 0
    cfn = None
    pending = None      # number of calls waiting for its cost line
    def resolve(token):
        m = re.match(r'\((\d+)\)(?: (.*))?', token)
        if not m: return token
        if m.group(2) is not None: names[m.group(1)] = m.group(2)
        return names.get(m.group(1), token)
    events = None
    for line in open(path, errors='replace'):
        line = line.rstrip('\n')
        if line.startswith('events:'): events = line.split()[1:]
        elif line.startswith('summary:') or line.startswith('totals:'): total = int(line.split()[1])
        elif line.startswith('fn='): resolve(line[3:]); cfn = None
        elif line.startswith('cfn='): cfn = resolve(line[4:])
        elif line.startswith('cfi=') or line.startswith('cfl='): pass
        elif line.startswith('calls='): pending = int(line[6:].split()[0])
        elif pending is not None and line and (line[0].isdigit() or line[0] in '+-*'):
            parts = line.split()
            cost = int(parts[1]) if len(parts) > 1 else 0
            calls[cfn] += pending; incl[cfn] += cost
            pending = None
    return total, calls, incl

if __name__ == '__main__':
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    path, *patterns = sys.argv[1:]
    total, calls, incl = parse(path)
    print(f'total {total}')
    for pat in patterns:
        rx = re.compile(pat)
        for name in sorted((n for n in calls if n and rx.search(n)), key=lambda n: -incl[n])[:4]:
            c = calls[name]
            print(f'{incl[name]:>15,d} Ir {100*incl[name]/total:5.1f} %  {c:>9,d} calls  {incl[name]/max(c,1):>14,.0f} Ir/call  {name[:110]}')
