"""The soak subset reproduces the committed 10,000-seed soak row for row.

Usage: python3 tests/soak_matches_committed.py NEW_RUNS_CSV [COMMITTED_RUNS_CSV_GZ]

Every row of NEW_RUNS_CSV (a `riskmerge soak` over the first N seeds) must equal, as text,
the committed row of the same seed and strategy in docs/experiments/soak/runs.csv.gz (the
full run of docs/experiments/soak/README.md). The oracle is the recorded output of an
earlier run, not the code under test: a behaviour change shows as the first differing row,
and the committed soak must then be regenerated (and the change said in the note).
Standard library only.
"""

import csv
import gzip
import sys
from pathlib import Path


def rows(lines):
    r = csv.reader(lines)
    header = next(r)
    seed, strategy = header.index('seed'), header.index('strategy')
    return header, {(row[seed], row[strategy]): row for row in r}


def main() -> int:
    new_path = Path(sys.argv[1])
    committed = Path(sys.argv[2]) if len(sys.argv) > 2 else \
        Path(__file__).resolve().parent.parent / 'docs/experiments/soak/runs.csv.gz'
    with open(new_path, newline='') as f:
        new_header, new = rows(f)
    with gzip.open(committed, 'rt', newline='') as f:
        old_header, old = rows(f)
    if new_header != old_header:
        print(f'{new_path}: header {new_header} differs from {committed}: {old_header}')
        return 1
    if not new:
        print(f'{new_path}: no rows')
        return 1
    differ = []
    for key, row in sorted(new.items(), key=lambda kv: (int(kv[0][0]), kv[0][1])):
        want = old.get(key)
        if want is None:
            print(f'seed {key[0]} {key[1]}: not in {committed}')
            return 1
        if row != want:
            cols = [f'{h}: {a} != {b}' for h, a, b in zip(new_header, row, want) if a != b]
            differ.append(f'seed {key[0]} {key[1]}: ' + '; '.join(cols))
    if differ:
        print(f'{len(differ)} of {len(new)} soak rows differ from {committed}:')
        for d in differ[:20]:
            print('  ' + d)
        return 1
    print(f'{len(new)} soak rows equal the committed ones ({committed.name})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
