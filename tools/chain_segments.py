#!/usr/bin/env python3
"""N_c two ways from final snapshots: the contact graph's components (as `analysis.structure`,
Fig. 7) and the segments left when the branch beads (three or more contacts) are taken out.

    tools/chain_segments.py SNAPSHOT.xyz...

Contacts are pairs closer than 1.02 a (a = 1 mm, the analysis' default contact_tol), with side
walls (no minimum image: the snapshots of the main case).  Prints per snapshot the
number-average component size N_c (single beads included), the fraction of the beads in
components of 12 or more, the number of four-bead components, the number-average segment size
(the beads with at most two contacts, grouped along their contacts) and the fraction of branch
beads.  docs/fidelity.md uses it to ask whether the paper's chains, which it does not define,
could end at branch points.
"""
import sys

A = 1e-3          # bead diameter [m]
CONTACT = 1.02    # contact distance / a


def positions(path):
    """The bead centres [m] of an extended-XYZ snapshot."""
    lines = open(path).read().split("\n")
    n = int(lines[0])
    return [tuple(float(v) for v in line.split()[1:4]) for line in lines[2:2 + n]]


def contacts(pts):
    """Each bead's contact partners, found on a grid of cells one contact distance wide."""
    c = A * CONTACT
    grid = {}
    for i, (x, y, _) in enumerate(pts):
        grid.setdefault((int(x / c), int(y / c)), []).append(i)
    adj = [[] for _ in pts]
    for (cx, cy), ids in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in grid.get((cx + dx, cy + dy), []):
                    for i in ids:
                        if j <= i:
                            continue
                        d2 = sum((pts[i][k] - pts[j][k]) ** 2 for k in range(3))
                        if d2 < c * c:
                            adj[i].append(j)
                            adj[j].append(i)
    return adj


def component_sizes(adj, keep):
    """Sizes of the connected components of the beads with keep[i] true."""
    seen = [False] * len(adj)
    sizes = []
    for s in range(len(adj)):
        if not keep[s] or seen[s]:
            continue
        stack, size = [s], 0
        seen[s] = True
        while stack:
            u = stack.pop()
            size += 1
            for v in adj[u]:
                if keep[v] and not seen[v]:
                    seen[v] = True
                    stack.append(v)
        sizes.append(size)
    return sizes


def main(paths):
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    for p in paths:
        adj = contacts(positions(p))
        n = len(adj)
        whole = component_sizes(adj, [True] * n)
        branch = [len(a) >= 3 for a in adj]
        segments = component_sizes(adj, [not b for b in branch])
        long_beads = sum(k for k in whole if k >= 12)
        fours = sum(1 for k in whole if k == 4)
        print(f"{p}: N_c {sum(whole) / len(whole):.2f}  in 12+ {long_beads / n:.2f}  four-bead {fours}"
              f"  segments {sum(segments) / len(segments):.2f}  branch beads {sum(branch) / n:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
