#!/usr/bin/env python3
"""Lengths of the functions in C++ files, longest first: from the line that opens a function's
header to its closing brace, both included (top-level and class-member functions, brace-matched
with strings and // comments left out; lambdas count inside their function).

    python3 tools/function_lengths.py [--top N] FILE...
    python3 tools/function_lengths.py --top 10 $(git ls-files 'sim/*.cpp' 'render/*.cpp' 'app/*.cpp')
"""
import argparse
import re

SIG = re.compile(r'^\s*(?!if|for|while|switch|return|else|catch|try|do\b)[\w:<>,&*~\[\] ]+?\b([\w~]+)\(.*$')
CODE = re.compile(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'|//.*')


def lengths(path):
    src = open(path, encoding='utf-8').read().split('\n')
    out, i = [], 0
    while i < len(src):
        line = src[i]
        m = SIG.match(line)
        if m and not line.rstrip().endswith(';') and not line.strip().startswith('//'):
            j = i  # the body's opening brace (the header may span lines)
            while j < len(src) and '{' not in src[j] and not src[j].rstrip().endswith(';'):
                j += 1
            if j < len(src) and '{' in src[j] and not re.search(r'=\s*\[', line):
                depth, k, started = 0, j, False
                while k < len(src):
                    code = CODE.sub('', src[k])
                    depth += code.count('{') - code.count('}')
                    started = started or '{' in code
                    if started and depth <= 0:
                        break
                    k += 1
                if k - i + 1 > 3:
                    out.append((k - i + 1, m.group(1), i + 1))
                i = k + 1 if not re.match(r'^\s*(class|struct)\b', line) else i + 1
                continue
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--top', type=int, default=0, help='print only the N longest (0: all)')
    ap.add_argument('files', nargs='+')
    args = ap.parse_args()
    rows = [(n, f, name, ln) for f in args.files for n, name, ln in lengths(f)]
    rows.sort(key=lambda r: -r[0])
    for n, f, name, ln in rows[:args.top or None]:
        print(f'{n:5d}  {f}:{ln}  {name}')


if __name__ == '__main__':
    main()
