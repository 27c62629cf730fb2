#!/usr/bin/env python3
"""N_c three ways from final snapshots: the contact graph's components (as `analysis.structure`,
Fig. 7), the components of the floor-lid contacts alone (a chain's beads touch the floor and
the lid in turn, so only contacts between a floor bead and a lid bead count), and the segments
left when the branch beads (three or more contacts) are taken out; and Fig. 6's distances on the
top-bottom contacts alone.

    tools/chain_segments.py [--xi XI_M] SNAPSHOT.xyz...

Contacts are pairs closer than 1.02 a (a = 1 mm, the analysis' default contact_tol), with side
walls (no minimum image: the snapshots of the main case).  Prints per snapshot the
number-average component size N_c (single beads included), the fraction of the beads in
components of 12 or more, the number of four-bead components, the number-average segment size
(the beads with at most two contacts, grouped along their contacts) and the fraction of branch
beads, then the floor-lid N_c and the mean |dz|/a and rho/a of the floor-lid contacts.  A bead
is at the lid when its centre is above (xi + h) / 2 over the cell bottom (z_cell and h from
the snapshot's Origin and Lattice, xi from --xi, default 85 um), as `analysis.structure`'s
lid_fraction.  docs/fidelity.md uses it to ask whether the paper's chains, which it does not
define, could end at branch points; tools/make_report.py imports measures().
"""
import re
import sys

A = 1e-3          # bead diameter [m]
CONTACT = 1.02    # contact distance / a


def snapshot(path):
    """The bead centres [m], z_cell [m] and h [m] of an extended-XYZ snapshot."""
    lines = open(path).read().split("\n")
    n = int(lines[0])
    head = lines[1]
    origin = re.search(r'Origin="([^"]*)"', head)
    lattice = re.search(r'Lattice="([^"]*)"', head)
    z_cell = float(origin.group(1).split()[2]) if origin else 0.0
    h = float(lattice.group(1).split()[8]) if lattice else float("nan")
    return [tuple(float(v) for v in line.split()[1:4]) for line in lines[2:2 + n]], z_cell, h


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


def measures(path, xi=85e-6):
    """The measures of one snapshot (lengths in units of a): N_c of the contact graph, of the
    floor-lid contacts and of the segments between branch beads; the fraction of the beads in
    components of 12 or more, four-bead components, branch beads, lid beads; the floor-lid
    contacts' number and mean |dz| and rho."""
    pts, z_cell, h = snapshot(path)
    adj = contacts(pts)
    n = len(adj)
    whole = component_sizes(adj, [True] * n)
    branch = [len(a) >= 3 for a in adj]
    segments = component_sizes(adj, [not b for b in branch])
    lid = [z - z_cell > 0.5 * (xi + h) for _, _, z in pts]
    fl = [[j for j in a if lid[j] != lid[i]] for i, a in enumerate(adj)]
    floor_lid = component_sizes(fl, [True] * n)
    dz, drho = [], []
    for i, a in enumerate(fl):
        for j in a:
            if j > i:
                dz.append(abs(pts[i][2] - pts[j][2]) / A)
                drho.append(((pts[i][0] - pts[j][0]) ** 2 + (pts[i][1] - pts[j][1]) ** 2) ** 0.5 / A)
    mean = (lambda v: sum(v) / len(v) if v else float("nan"))
    return {"N": n, "N_c": sum(whole) / len(whole), "N_c_floor_lid": sum(floor_lid) / len(floor_lid),
            "N_c_segments": sum(segments) / len(segments) if segments else float("nan"),
            "long_fraction": sum(k for k in whole if k >= 12) / n, "four_bead": sum(1 for k in whole if k == 4),
            "branch_fraction": sum(branch) / n, "lid_fraction": sum(lid) / n,
            "top_bottom_pairs": len(dz), "top_bottom_dz_over_a": mean(dz), "top_bottom_drho_over_a": mean(drho)}


def main(args):
    xi = 85e-6
    if args[:1] == ["--xi"] and len(args) >= 2:
        xi, args = float(args[1]), args[2:]
    if not args or args[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    for p in args:
        m = measures(p, xi)
        print(f"{p}: N_c {m['N_c']:.2f}  in 12+ {m['long_fraction']:.2f}  four-bead {m['four_bead']}"
              f"  segments {m['N_c_segments']:.2f}  branch beads {m['branch_fraction']:.3f}"
              f"  floor-lid N_c {m['N_c_floor_lid']:.2f}  floor-lid dz/a {m['top_bottom_dz_over_a']:.3f}"
              f" rho/a {m['top_bottom_drho_over_a']:.3f} ({m['top_bottom_pairs']} pairs)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
