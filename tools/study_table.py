#!/usr/bin/env python3
"""Mean and standard error between seeds of `magbeads sweep` folders.

    tools/study_table.py [--markdown] [--label NAME=DIR]... DIR...

Each DIR is a sweep folder (DIR/sweep.json and one folder per variant).  Variants that differ
only in `run.seed` form one group; for each group the table gives, per quantity, the mean over
the seeds and its standard error, the sample standard deviation between seeds divided by
sqrt(n) (n = seeds that produced the quantity).  Quantities come from each variant's
summary.json:

  sigma_x, sigma_y      Gaussian-fit width of the v_x, v_y PDF [cm/s] (Fig. 3)
  kurt_x, kurt_y        kurtosis of v_x, v_y [1] (3 for a Gaussian)
  lid, stars, star_f    lid fraction, stars per sample, fraction of beads in stars
  upright               3 (upright triangles) / N
  N_c                   mean chain size (Fig. 7)
  d_z, d_rho            first-neighbour distances / a (Fig. 6)
  p2_drho, ratio        g(rho)'s second peak / d_rho and first/second peak height ratio
  p2-2drho              (second peak - 2 d_rho) / a

all of them window means (analysis.structure, analysis.g_rho) where the run has them.  A
quantity that no variant of a table has is left out.
"""
import json
import math
import os
import sys


def get(d, *path):
    for k in path:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return None
        d = d[k]
    return d


QUANTITIES = [
    ("sigma_x", lambda s: _scale(get(s, "analysis", "velocity_pdf", "vx", "fit_sigma_m_per_s"), 100)),
    ("sigma_y", lambda s: _scale(get(s, "analysis", "velocity_pdf", "vy", "fit_sigma_m_per_s"), 100)),
    ("kurt_x", lambda s: get(s, "analysis", "velocity_pdf", "vx", "kurtosis")),
    ("kurt_y", lambda s: get(s, "analysis", "velocity_pdf", "vy", "kurtosis")),
    ("lid", lambda s: get(s, "analysis", "structure", "lid_fraction")),
    ("stars", lambda s: get(s, "analysis", "structure", "stars")),
    ("star_f", lambda s: get(s, "analysis", "structure", "star_bead_fraction")),
    ("upright", lambda s: get(s, "analysis", "structure", "upright_fraction")),
    ("N_c", lambda s: get(s, "analysis", "structure", "N_c")),
    ("d_z", lambda s: get(s, "analysis", "structure", "dz_over_a")),
    ("d_rho", lambda s: get(s, "analysis", "structure", "drho_over_a")),
    ("p2_drho", lambda s: get(s, "analysis", "g_rho", "g_peak2_over_drho")),
    ("p2-2drho", lambda s: _p2_offset(s)),
    ("ratio", lambda s: get(s, "analysis", "g_rho", "g_peak_ratio")),
]


def _p2_offset(s):
    """(second peak - 2 d_rho) / a: near 0 for chains, about -0.2 for stars (sqrt(3) d_rho)."""
    p2 = get(s, "analysis", "g_rho", "g_peak2_over_a")
    d = get(s, "analysis", "g_rho", "g_peak_drho_over_a")
    return None if p2 is None or d is None else p2 - 2.0 * d


def _scale(v, f):
    return None if v is None else v * f


def mean_se(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    n = len(xs)
    if n == 0:
        return None, None, 0
    m = sum(xs) / n
    if n == 1:
        return m, None, 1
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, sd / math.sqrt(n), n


def load(label, d):
    with open(os.path.join(d, "sweep.json")) as f:
        sw = json.load(f)
    keys = sw["keys"]
    groups = {}
    for r in sw["rows"]:
        name = r["variant"]
        # The group: the variant's swept values without the seed's (sweep.json's keys and values).
        key = "_".join(f"{k}={v}" for k, v in zip(keys, r["values"]) if k != "run.seed")
        path = os.path.join(d, name, "summary.json")
        s = None
        if r.get("status") == "ok" and os.path.exists(path):
            with open(path) as f:
                s = json.load(f)
        groups.setdefault(key, []).append((name, r.get("status"), s))
    return [(label, key, members) for key, members in groups.items()]


def main(argv):
    md = False
    dirs = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--markdown":
            md = True
        elif a == "--label":
            i += 1
            lab, d = argv[i].split("=", 1)
            dirs.append((lab, d))
        elif a.startswith("-"):
            print(__doc__, file=sys.stderr)
            return 2
        else:
            dirs.append((os.path.basename(os.path.normpath(a)), a))
        i += 1
    if not dirs:
        print(__doc__, file=sys.stderr)
        return 2
    groups = []
    for lab, d in dirs:
        groups += load(lab, d)
    cols = [(n, f) for n, f in QUANTITIES
            if any(f(s) is not None for _, _, ms in groups for _, _, s in ms if s is not None)]
    head = ["run", "variant", "seeds"] + [n for n, _ in cols]
    lines = []
    for lab, key, ms in groups:
        ok = [s for _, st, s in ms if s is not None]
        cells = [lab, key or "-", f"{len(ok)}/{len(ms)}"]
        for n, f in cols:
            m, se, k = mean_se([f(s) for s in ok])
            if m is None:
                cells.append("")
            elif se is None:
                cells.append(f"{m:.3g}")
            else:
                cells.append(f"{m:.3g} ± {se:.2g}")
        lines.append(cells)
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for c in lines:
            print("| " + " | ".join(c) + " |")
    else:
        w = [max(len(str(r[k])) for r in [head] + lines) for k in range(len(head))]
        for r in [head] + lines:
            print("  ".join(str(c).ljust(w[k]) for k, c in enumerate(r)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
