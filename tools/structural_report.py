#!/usr/bin/env python3
"""The structural table and plot of docs/accuracy.md, from the sweeps of bench/structural.sh.

    tools/structural_report.py OUTDIR [REPORT.md PLOT.png] [--default NAME]

OUTDIR/patch/NAME and OUTDIR/fig3/NAME are `magbeads sweep` folders, one per numerics setting
(NAME as in bench/structural.sh; "ref" is the reference: dt = 1e-5 s, the paper's 10 mm
cutoff without a tail, the dipoles every step).  For every setting and every observable:
the mean over seeds and its standard error between seeds (tools/study_table.py), and its
shift from the reference in units of the combined standard error,
    z = (m - m_ref) / sqrt(se^2 + se_ref^2).
g(rho)'s peaks are read on 0.01 a bins, so their standard error between seeds is often zero:
each peak position's error is floored at one bin / sqrt(12) per setting.  A setting is
"within" when every |z| <= 2.  With ~30 comparisons per setting, about 1.5 of them pass
|z| = 2 by chance alone even when nothing changed (a 5 % two-sided rate), so the table gives
the count beyond 2 and the largest |z| beside the verdict.  The time is the mean wall time of
one patch run (two runs side by side on 2 cores, as the study runs them).
Writes the table between the markers `<!-- structural table -->` and
`<!-- end of structural table -->` of REPORT.md and the plot (largest |z| against time per
run) to PLOT.png; without them, prints the table.
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_table  # noqa: E402

BIN = 0.01  # a, the g(rho) bin of the analysis
PATCH_Q = ["lid", "star_f", "N_c", "p2-2drho", "ratio", "upright", "d_z", "d_rho"]
FLOOR = {"p2-2drho": BIN / math.sqrt(12)}


def groups(d, by):
    """{value of key `by`: [summary, ...]} of the ok variants of sweep folder d; wall times."""
    out, walls = {}, []
    if not os.path.exists(os.path.join(d, "sweep.json")):
        # A sweep still running: its finished variants, keyed by the value in the folder name.
        for name in sorted(os.listdir(d)):
            p = os.path.join(d, name, "summary.json")
            if not os.path.exists(p):
                continue
            with open(p) as f:
                s = json.load(f)
            if s.get("status") != "ok":
                continue
            m = re.search(re.escape(by) + r"=([^_]+)", name)
            out.setdefault(m.group(1) if m else "-", []).append(s)
            w = (s.get("performance") or {}).get("wall_time_s")
            if w is not None:
                walls.append(w)
        return out, walls
    with open(os.path.join(d, "sweep.json")) as f:
        sw = json.load(f)
    for r in sw["rows"]:
        if r.get("status") != "ok":
            continue
        vals = dict(zip(sw["keys"], r["values"]))
        p = os.path.join(d, r["variant"], "summary.json")
        if not os.path.exists(p):
            continue
        with open(p) as f:
            s = json.load(f)
        out.setdefault(vals.get(by, "-"), []).append(s)
        if r.get("wall_s") is not None:
            walls.append(r["wall_s"])
    return out, walls


def quantity(name):
    for n, f in study_table.QUANTITIES:
        if n == name:
            return f
    raise KeyError(name)


def stats(summaries, name):
    f = quantity(name)
    m, se, n = study_table.mean_se([f(s) for s in summaries])
    return m, se, n


def fig3_stats(summaries):
    """sigma (mean of the x and y fits) [cm/s] and kurtosis (mean of x and y) per seed."""
    sig, kur = [], []
    for s in summaries:
        sx, sy = quantity("sigma_x")(s), quantity("sigma_y")(s)
        kx, ky = quantity("kurt_x")(s), quantity("kurt_y")(s)
        if sx is not None and sy is not None:
            sig.append(0.5 * (sx + sy))
        if kx is not None and ky is not None:
            kur.append(0.5 * (kx + ky))
    return study_table.mean_se(sig), study_table.mean_se(kur)


def z_of(a, b, floor=0.0):
    (m, se, _), (mr, ser, _) = a, b
    if m is None or mr is None:
        return None
    se = max(se or 0.0, floor)
    ser = max(ser or 0.0, floor)
    c = math.sqrt(se * se + ser * ser)
    if c == 0:
        return 0.0 if m == mr else math.inf
    return (m - mr) / c


def fmt(m, se):
    if m is None:
        return ""
    return f"{m:.3g}" if se is None else f"{m:.3g} ± {se:.2g}"


def main(argv):
    default = None
    args = []
    i = 0
    while i < len(argv):
        if argv[i] == "--default":
            default = argv[i + 1]
            i += 1
        else:
            args.append(argv[i])
        i += 1
    if len(args) not in (1, 3):
        print(__doc__, file=sys.stderr)
        return 2
    out = args[0]
    pdir, fdir = os.path.join(out, "patch"), os.path.join(out, "fig3")
    if not os.path.isdir(os.path.join(pdir, "ref")):
        print(f"structural_report: no reference sweep {pdir}/ref", file=sys.stderr)
        return 2
    names = sorted(n for n in os.listdir(pdir) if os.path.isdir(os.path.join(pdir, n)))
    names.sort(key=lambda n: (n != "ref", n))
    ref, _ = groups(os.path.join(pdir, "ref"), "cell.h")
    ref_f3 = None
    if os.path.isdir(os.path.join(fdir, "ref")):
        g, _ = groups(os.path.join(fdir, "ref"), "-")
        ref_f3 = fig3_stats(g.get("-", []))
    base_name = "dt1e-5"
    base = groups(os.path.join(pdir, base_name), "cell.h")[0] if os.path.isdir(os.path.join(pdir, base_name)) else None
    rows, points = [], []
    for n in names:
        g, walls = groups(os.path.join(pdir, n), "cell.h")
        zb = []
        if base is not None and n not in ("ref", base_name):
            for h in sorted(base):
                for q in PATCH_Q:
                    z = z_of(stats(g.get(h, []), q), stats(base[h], q), FLOOR.get(q, 0.0))
                    if z is not None:
                        zb.append((abs(z), f"{q}@{h}", z))
        zs, cells = [], []
        for h in sorted(ref):
            for q in PATCH_Q:
                a, b = stats(g.get(h, []), q), stats(ref[h], q)
                z = z_of(a, b, FLOOR.get(q, 0.0))
                if z is not None:
                    zs.append((abs(z), f"{q}@{h}", z))
                cells.append((h, q, a, z))
        f3 = None
        if os.path.isdir(os.path.join(fdir, n)):
            gf, _ = groups(os.path.join(fdir, n), "-")
            f3 = fig3_stats(gf.get("-", []))
            if ref_f3:
                for label, a, b in (("sigma", f3[0], ref_f3[0]), ("kurtosis", f3[1], ref_f3[1])):
                    z = z_of(a, b)
                    if z is not None:
                        zs.append((abs(z), f"Fig3 {label}", z))
        wall = sum(walls) / len(walls) if walls else float("nan")
        seeds = min((len(v) for v in g.values()), default=0)
        worst = max(zs) if zs else (0.0, "-", 0.0)
        beyond = sum(1 for z in zs if z[0] > 2)
        worst_b = max(zb) if zb else None
        rows.append((n, seeds, wall, cells, f3, worst, beyond, len(zs), worst_b, sum(1 for z in zb if z[0] > 2), len(zb)))
        points.append((n, wall, worst[0]))
    t_ref = rows[0][2]
    lines = []
    lines.append("| setting | seeds | time per patch run [s] | speed-up | beyond 2 SE of ref | largest shift from ref | within 2 SE of ref | beyond 2 SE of dt1e-5 | largest shift from dt1e-5 |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for n, seeds, wall, cells, f3, worst, beyond, nz, wb, bb, nb in rows:
        mark = " (default)" if n == default else ""
        ok = "reference" if n == "ref" else ("yes" if worst[0] <= 2 else "no")
        bcol = "" if wb is None else f"{bb} of {nb} | {wb[2]:+.1f} ({wb[1]})"
        lines.append(f"| {n}{mark} | {seeds} | {wall:.1f} | {t_ref / wall:.2f}x | {beyond} of {nz} | "
                     f"{worst[2]:+.1f} ({worst[1]}) | {ok} | {bcol or ' | '} |")
    lines.append("")
    lines.append("Per height, mean ± standard error between seeds, and the shift from the reference in "
                 "combined standard errors (in brackets):")
    lines.append("")
    head = "| setting | h | " + " | ".join(PATCH_Q) + " |"
    lines.append(head)
    lines.append("|" + "---|" * (len(PATCH_Q) + 2))
    for n, seeds, wall, cells, f3, worst, beyond, nz, *_ in rows:
        for h in sorted(ref):
            cs = []
            for (hh, q, a, z) in cells:
                if hh != h:
                    continue
                t = fmt(a[0], a[1])
                if n != "ref" and z is not None and math.isfinite(z):
                    t += f" ({z:+.1f})"
                elif n != "ref" and z is not None:
                    t += " (inf)"
                cs.append(t)
            lines.append(f"| {n} | {h} | " + " | ".join(cs) + " |")
    lines.append("")
    lines.append("Fig. 3's single bead (4 seeds): sigma [cm/s] and kurtosis, mean of v_x and v_y:")
    lines.append("")
    lines.append("| setting | sigma | kurtosis |")
    lines.append("|---|---|---|")
    for n, seeds, wall, cells, f3, worst, beyond, nz, *_ in rows:
        if f3:
            lines.append(f"| {n} | {fmt(f3[0][0], f3[0][1])} | {fmt(f3[1][0], f3[1][1])} |")
    text = "\n".join(lines)
    if len(args) == 1:
        print(text)
        return 0
    report, plot = args[1], args[2]
    with open(report) as f:
        doc = f.read()
    a, b = "<!-- structural table -->", "<!-- end of structural table -->"
    if a not in doc or b not in doc:
        print(f"structural_report: {report} has no {a} ... {b} markers", file=sys.stderr)
        return 2
    doc = doc[:doc.index(a) + len(a)] + "\n" + text + "\n" + doc[doc.index(b):]
    with open(report + ".tmp", "w") as f:
        f.write(doc)
    os.replace(report + ".tmp", report)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for n, t, z in points:
        if n == "ref":
            ax.axvline(t, color="0.6", lw=0.8)
            ax.annotate("ref", (t, 0.1), fontsize=8)
            continue
        zz = min(z, 10.0)
        ax.plot(t, zz, "o", color="C3" if n == default else ("C0" if z <= 2 else "C1"))
        ax.annotate(n + (" (default)" if n == default else ""), (t, zz), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    ax.axhline(2, color="k", lw=0.8, ls="--")
    ax.set_xlabel("wall time per patch run [s] (2 runs side by side, 2 cores)")
    ax.set_ylabel("largest |shift| from ref [combined SE]")
    ax.set_title("Structure under the paper's protocol against run time")
    fig.tight_layout()
    fig.savefig(plot + ".tmp.png", dpi=120)
    os.replace(plot + ".tmp.png", plot)
    print(f"structural_report: {report} and {plot} written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
