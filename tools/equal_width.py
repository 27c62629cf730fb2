#!/usr/bin/env python3
"""The curve of equal Fig. 3 width in (e_s, alpha), from sweeps of scenes/study/fig3_grid.yaml.

    tools/equal_width.py DIR... [--target-e 0.7 --target-alpha 0.044] [--markdown]

For every (e_s, alpha) of the grid: the mean over seeds of the fitted sigma of v_x and v_y
(both directions are equivalent; their mean is the width used) and of the kurtosis, with
standard errors between seeds.  The target width is the grid's value at the paper's point
(0.7, 0.044).  For each e_s, alpha* is where sigma(alpha) crosses the target, interpolated
linearly in (ln alpha, ln sigma) between the two grid values that bracket it; its error comes
from the standard errors of sigma at those two points (propagated through the interpolation;
the target's own error is given apart).
"""
import json
import math
import os
import sys

import study_table  # the same directory


def mean_se(xs):
    """Mean and standard error between seeds (NaN for one seed), as tools/study_table.py."""
    m, se, _ = study_table.mean_se(xs)
    return m, float("nan") if se is None else se


def main(argv):
    te, ta = 0.7, 0.044
    md = False
    dirs = []
    i = 0
    while i < len(argv):
        if argv[i] == "--target-e":
            te = float(argv[i + 1]); i += 1
        elif argv[i] == "--target-alpha":
            ta = float(argv[i + 1]); i += 1
        elif argv[i] == "--markdown":
            md = True
        else:
            dirs.append(argv[i])
        i += 1
    if not dirs:
        print(__doc__, file=sys.stderr)
        return 2
    cells = {}
    for d in dirs:
        sw = json.load(open(os.path.join(d, "sweep.json")))
        keys = sw["keys"]
        for r in sw["rows"]:
            if r.get("status") != "ok":
                continue
            s = json.load(open(os.path.join(d, r["variant"], "summary.json")))
            kv = dict(zip(keys, r["si"]))
            e = float(kv["contact.e_floor"])
            a = float(kv["contact.floor_tilt_max"])
            v = s["analysis"]["velocity_pdf"]
            # The Gaussian fit's sigma; where the fit fails (a PDF far from Gaussian, as in the
            # runaway regime of large alpha) the samples' standard deviation stands in.
            sx = v["vx"]["fit_sigma_m_per_s"] if v["vx"]["fit_sigma_m_per_s"] is not None else v["vx"]["std_m_per_s"]
            sy = v["vy"]["fit_sigma_m_per_s"] if v["vy"]["fit_sigma_m_per_s"] is not None else v["vy"]["std_m_per_s"]
            sig = 0.5 * (sx + sy) * 100
            kur = 0.5 * (v["vx"]["kurtosis"] + v["vy"]["kurtosis"])
            cells.setdefault((e, a), []).append((sig, kur))
    es = sorted({e for e, _ in cells})
    als = sorted({a for _, a in cells})
    stat = {k: (mean_se([x[0] for x in v]), mean_se([x[1] for x in v]), len(v)) for k, v in cells.items()}
    def cell(e, a, fmt, empty):
        if (e, a) not in stat:
            return empty
        (sm, ss), (km, ks), _ = stat[(e, a)]
        return fmt.format(sm=sm, ss=ss, km=km, ks=ks)

    if md:
        fmt = "{sm:.2f} ± {ss:.2f} ({km:.1f} ± {ks:.1f})"
        print("| e_s \\ alpha | " + " | ".join(f"{a:g}" for a in als) + " |")
        print("|---|" + "---|" * len(als))
        for e in es:
            print(f"| {e:g} | " + " | ".join(cell(e, a, fmt, "") for a in als) + " |")
    else:
        fmt = "{sm:5.2f}±{ss:4.2f} k{km:4.1f}±{ks:3.1f}"
        print("sigma [cm/s] (mean of v_x and v_y fits) and kurtosis, mean +- SE over seeds")
        print("e_s \\ alpha  " + "  ".join(f"{a:>17g}" for a in als))
        for e in es:
            print(f"{e:<11g}  " + "  ".join(cell(e, a, fmt, " " * 17) for a in als))
    if (te, ta) not in stat:
        print(f"no grid point at the target ({te}, {ta})", file=sys.stderr)
        return 1
    (target, target_se), (tk, tks), _ = stat[(te, ta)]
    print(f"\ntarget width sigma({te}, {ta}) = {target:.3f} ± {target_se:.3f} cm/s, kurtosis {tk:.2f} ± {tks:.2f}")
    print("alpha*(e_s): the alpha of equal width, interpolated in (ln alpha, ln sigma)")
    for e in es:
        pts = [(a, stat[(e, a)][0]) for a in als if (e, a) in stat]
        found = None
        for (a0, (s0, e0)), (a1, (s1, e1)) in zip(pts, pts[1:]):
            if (s0 - target) * (s1 - target) <= 0 and s0 != s1:
                la0, la1, ls0, ls1, lt = math.log(a0), math.log(a1), math.log(s0), math.log(s1), math.log(target)
                w = (lt - ls0) / (ls1 - ls0)
                astar = math.exp(la0 + w * (la1 - la0))
                # d ln alpha* / d ln s0 and / d ln s1; relative SE of sigma at each point
                slope = (la1 - la0) / (ls1 - ls0)
                d0 = slope * (w - 1.0) * (e0 / s0)
                d1 = -slope * w * (e1 / s1)
                rel = math.sqrt(d0 * d0 + d1 * d1)
                found = (astar, astar * rel)
                break
        if found:
            print(f"  e_s = {e:g}: alpha* = {found[0]:.4f} ± {found[1]:.4f}")
        else:
            print(f"  e_s = {e:g}: the grid's alpha range does not bracket the target")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
