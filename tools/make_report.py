#!/usr/bin/python3
"""Writes docs/reproduction.md from the runs of tools/reproduce.sh: each claim of the paper with
its value, ours as the mean and standard error between seeds, the tolerance and the verdict;
the numerics and calibration of every run (read from the runs); the per-height tables, the
extras (ramp rate, the printed (e_s, alpha), the paper's numerics), the figures and the command
of every run.  Every number is read from the run folders (summary.json, scene.resolved.yaml,
theta.csv, snapshots/final.xyz); nothing is typed in by hand.  Wall times and dates are kept
under the last heading, "## Wall time", so that everything above it depends on the runs alone.

    tools/make_report.py --runs RUNS --img IMGDIR -o REPORT.md [--reduced] [--command CMD]
                         [--why WHY.md] [--note TEXT]

Where a claim is not met the report gives the numbers and the paragraph of WHY.md (default
docs/reproduction-why.md) under the heading `## <claim id>`, or says that none is written.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chain_segments  # noqa: E402

# Tolerances, each one a wrong structure fails (docs/fidelity.md, "What is measured", and the
# rule of its section 6).
TOL_EQ9 = 0.05            # |d_z/a - Eq. 9a|, |d_rho/a - Eq. 9b| below h/a = 1.95
TOL_TRIANGLE = 0.05       # |dz/a - sqrt(3)/2|, |drho/a - 1/2| of the top-bottom contacts above 1.95
NC_CRYSTAL = (0.9, 1.1)   # N_c of the crystal
NC_PEAK = (4.0, 6.0)      # the N_c maximum of the labyrinths ("about 5")
NC_PEAK_H = (1.6, 1.8)    # ... reached within these h/a
NC_TRI = (2.7, 3.3)       # N_c of the triangles at h/a = 2.0
TOL_P2 = 0.1              # |second g(rho) peak - 2 d_rho| / a of chains at h/a = 1.8
RATIO = (3.0, 5.0)        # g(rho) first / second peak at h/a = 1.8 ("about 4")
LID_CHAINS = 1 / 3        # lid fraction of chains at least (stars 1/4, chains 1/2)
UPRIGHT = 2 / 3           # upright fraction at h/a = 2.0 ("every bead in a triangle")
TOL_CROSS = 0.03          # crossover height against the free-triangle threshold
TOL_MESH = 0.2            # the top beads' g(rho) peak against Eq. 10's s/a
THETA_CONTRAST = 2.0      # each theta peak over its higher neighbouring trough
THETA_HALF = 10.0         # half width of the peak and trough windows [deg]
TOL_OPENING = 10.0        # the V's interior angle against the paper's ~75 deg
FIG3_WIDTH = 0.10         # Fig. 3 sigma against the printed pair's, relative
FIG3_KURT = 0.5           # |kurtosis - 3| of a Gaussian PDF
FIT_MEAN = 0.1            # a fit is bad when |fit mean - sample mean| > 0.1 sample std
FIT_SIGMA = 0.2           # ... or |fit sigma / sample std - 1| > 0.2
SHIFT_SE = 2.0            # numerics agree when every shift is within 2 combined standard errors


# ----------------------------------------------------------------------------- reading the runs
def resolved(path):
    """scene.resolved.yaml as {section.key: text}."""
    out, sec = {}, None
    try:
        lines = open(path).read().splitlines()
    except OSError:
        return out
    for line in lines:
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if not line.startswith(" "):
            sec = line.split(":")[0].strip()
        elif line.startswith("  ") and not line.startswith("   ") and ":" in line:
            k, v = line.strip().split(":", 1)
            out[f"{sec}.{k.strip()}"] = v.strip()
    return out


def load_runs(root):
    runs = []
    for d, subs, files in os.walk(root):
        subs[:] = sorted(s for s in subs if not s.endswith(".partial") and s not in ("logs", "snapshots"))
        if "reproduce.json" in files and "summary.json" in files:
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            if s.get("status") != "ok":
                continue
            with open(os.path.join(d, "reproduce.json")) as f:
                info = json.load(f)
            runs.append({"dir": d, "s": s, "info": info, "group": info["group"], "seed": info["seed"],
                         "scene": resolved(os.path.join(d, "scene.resolved.yaml"))})
    groups = {}
    for r in sorted(runs, key=lambda r: (r["group"], r["seed"])):
        groups.setdefault(r["group"], []).append(r)
    return groups


def ms(vals):
    """Mean, standard error between seeds (sample std / sqrt(n)) and n of the finite values."""
    v = [x for x in vals if x is not None and isinstance(x, (int, float)) and math.isfinite(x)]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else float("nan")
    return m, se, len(v)


def f(v, nd=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    return f"{v:.{nd}f}"


def pm(t, nd=3):
    m, se, n = t
    if m is None:
        return "—"
    return f"{f(m, nd)} ± {f(se, nd)}" if n > 1 else f"{f(m, nd)} (1 seed)"


def inside(v, lo, hi):
    return v is not None and lo <= v <= hi


# ----------------------------------------------------------------------------- per-run measures
def structure_of(r):
    """The measures of one Figs. 5-8 run: the window means of analysis.structure and g_rho, and
    from its final snapshot the three N_c and the top-bottom contacts."""
    if "_m" in r:
        return r["_m"]
    an = r["s"].get("analysis", {})
    st, g = an.get("structure", {}), an.get("g_rho", {})
    m = {"h": st.get("h_over_a"), "dz": st.get("dz_over_a"), "drho": st.get("drho_over_a"),
         "eq9_dz": st.get("eq9_dz_over_a"), "eq9_drho": st.get("eq9_drho_over_a"), "N_c": st.get("N_c"),
         "lid": st.get("lid_fraction"), "star_f": st.get("star_bead_fraction"), "upright": st.get("upright_fraction"),
         "triangles": st.get("triangles"), "ratio": g.get("g_peak_ratio"), "top_peak": g.get("top_first_peak_over_a"),
         "mesh": g.get("eq10_mesh_over_a")}
    p2, d = g.get("g_peak2_over_a"), g.get("g_peak_drho_over_a")
    m["p2dev"] = p2 - 2 * d if p2 is not None and d is not None else None
    snap = os.path.join(r["dir"], "snapshots", "final.xyz")
    if os.path.exists(snap):
        sm = chain_segments.measures(snap, r["s"]["parameters"].get("sandpaper_thickness_m", 85e-6))
        m.update({"N_c_fl": sm["N_c_floor_lid"], "N_c_seg": sm["N_c_segments"], "N_c_final": sm["N_c"],
                  "tb_dz": sm["top_bottom_dz_over_a"], "tb_drho": sm["top_bottom_drho_over_a"],
                  "tb_pairs": sm["top_bottom_pairs"]})
    r["_m"] = m
    return m


def stat(group, key):
    return ms([structure_of(r).get(key) for r in group])


def kind(lid, star_f, upright, p2dev, n_c):
    """The structure type from the lid fraction, the star fraction, the upright fraction,
    g(rho)'s second peak and N_c (docs/fidelity.md, "What is measured")."""
    if None in (lid, star_f, upright, n_c):
        return "—"
    if upright >= 1 / 3:
        return "triangles"
    if n_c < 1.2:
        return "monolayer"
    if star_f >= 0.5 or (p2dev is not None and p2dev < -TOL_P2 and lid < LID_CHAINS):
        return "stars"
    if lid >= LID_CHAINS and p2dev is not None and abs(p2dev) <= TOL_P2:
        return "chains"
    return "mixed"


def kind_of(group):
    return kind(*(stat(group, k)[0] for k in ("lid", "star_f", "upright", "p2dev", "N_c")))


def fig3_of(r):
    """sigma (mean of the v_x, v_y fits) [cm/s], kurtosis (mean of both) and whether both fits
    pass: the run's own fit_status ("ok" or "failed: ...") where summary.json has it, else the fit's mean and sigma against
    the samples' moments."""
    vp = r["s"]["analysis"]["velocity_pdf"]
    sig, kur, ok, why = [], [], True, []
    for c in ("vx", "vy"):
        v = vp[c]
        fs, fm, sd, mean = v.get("fit_sigma_m_per_s"), v.get("fit_mean_m_per_s"), v.get("std_m_per_s"), v.get("mean_m_per_s")
        if "fit_status" in v:
            good = v["fit_status"] == "ok"
        elif "fit_ok" in v:
            good = bool(v["fit_ok"])
        else:
            good = (fs is not None and sd and fm is not None and abs(fm - mean) <= FIT_MEAN * sd
                    and abs(fs / sd - 1) <= FIT_SIGMA)
        if not good:
            ok = False
            why.append(f"{c}: fit mean {f(fm * 100 if fm is not None else None, 2)} cm/s, sigma "
                       f"{f(fs * 100 if fs is not None else None, 2)} cm/s; samples {f(mean * 100, 2)}, {f(sd * 100, 2)} cm/s")
        sig.append((fs if good and fs else sd) * 100)
        kur.append(v.get("kurtosis"))
    return sum(sig) / 2, sum(kur) / 2, ok, why


def theta_contrast(r):
    """For each of the six theta peaks (0, 60, ..., 300 deg): the mean count per bin within
    THETA_HALF of the peak over that of the higher of its two neighbouring troughs (30 deg
    away), from theta.csv."""
    path = os.path.join(r["dir"], "theta.csv")
    if not os.path.exists(path):
        return None
    rows = [line.split(",") for line in open(path).read().splitlines()[1:] if line]
    bins = [(0.5 * (float(x[0]) + float(x[1])), float(x[2])) for x in rows]

    def window(c):
        v = [n for mid, n in bins if abs((mid - c + 180) % 360 - 180) <= THETA_HALF]
        return sum(v) / len(v), len(v)

    out = []
    for k in range(6):
        peak, _ = window(60 * k)
        lo, n = window(60 * k - 30)
        hi, _ = window(60 * k + 30)
        out.append(peak / max(lo, hi, 1.0 / n))
    return out


def domain_shares(r):
    """The share of each herringbone domain (0, 1, 2) among the wedges of wedges.csv [%], or None."""
    path = os.path.join(r["dir"], "wedges.csv")
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        domains = [row["domain"] for row in csv.DictReader(fh)]
    return [100.0 * domains.count(str(k)) / len(domains) for k in range(3)] if domains else None


def numerics(r):
    sc = r["scene"]
    return (sc.get("run.dt"), sc.get("magnetic.far_every"), sc.get("magnetic.near_every"), sc.get("magnetic.cutoff"),
            sc.get("magnetic.tail"), sc.get("contact.e_floor"), sc.get("contact.floor_tilt_max"))


def crossing(hs, us, level=0.5):
    """The first h at which u rises through level, linearly interpolated."""
    for (h0, u0), (h1, u1) in zip(zip(hs, us), zip(hs[1:], us[1:])):
        if u0 is not None and u1 is not None and u0 < level <= u1:
            return h0 + (level - u0) * (h1 - h0) / (u1 - u0)
    return None


def read_why(path):
    out, key = {}, None
    if not path or not os.path.exists(path):
        return out
    for line in open(path).read().splitlines():
        m = re.match(r"^## (\S+)\s*$", line)
        if m:
            key = m.group(1)
            out[key] = []
        elif key:
            out[key].append(line)
    return {k: "\n".join(v).strip() for k, v in out.items() if "\n".join(v).strip()}


# ----------------------------------------------------------------------------- the report
def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--img", required=True)
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--reduced", action="store_true")
    ap.add_argument("--command", default="tools/reproduce.sh")
    ap.add_argument("--why", help="paragraphs for the claims not met (default docs/reproduction-why.md)")
    ap.add_argument("--note", default="", help="a sentence on how the runs were made, under the wall times")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    why_path = a.why or os.path.join(root, "docs", "reproduction-reduced-why.md" if a.reduced else "reproduction-why.md")
    why = read_why(why_path)
    why_rel = os.path.relpath(why_path, root)
    G = load_runs(a.runs)
    if not G:
        sys.exit(f"make_report: no finished runs of tools/reproduce.sh in {a.runs}")
    rel = os.path.relpath(a.img, os.path.dirname(os.path.abspath(a.out)))
    heights = sorted(((structure_of(g[0])["h"], k, g) for k, g in G.items() if k.startswith("fig5_8/")), key=lambda t: t[0])
    hgroup = {round(h, 2): g for h, _, g in heights}
    seeds = sorted({r["seed"] for g in G.values() for r in g})

    L = []
    w = L.append
    w("# Reproduction of Opsomer et al., PRE 102, 042907 (2020)" + (" — REDUCED RUNS" if a.reduced else ""))
    w("")
    w(f"Generated by `{a.command}` (`tools/make_report.py` reads every number from the run folders). "
      f"Each number is the mean over seeds with its standard error between seeds (sample standard deviation / "
      f"sqrt(n)); seeds {seeds[0]}-{seeds[-1]}, n per point in the tables. Each verdict compares the mean with the "
      "tolerance beside it, chosen so that the wrong structure (stars where the paper has chains, no herringbone "
      "order, a fat-tailed PDF) fails it. The numerics and calibration of every run are in the next section; "
      "the study behind the calibration is [fidelity.md](fidelity.md).")
    w("")
    if a.reduced:
        w("> **These are the reduced runs** (`scenes/ci/*.yaml`): 20 mm x 20 mm cells of N = 255 beads instead of "
          "60 mm x 60 mm of N = 2291, the field ramped in 0.5 s and held 0.5 s instead of 10 s and 10 s, averages "
          "over the last 0.3 s; Fig. 3 over 10 s, Fig. 4 in 45 mm x 45 mm (N = 500) for 1 s, the idealized system "
          "for 0.5 s. They test the tools and show the qualitative effects; they are not the paper's runs, and most "
          "structural claims are expected to fail on them. The full runs are in [reproduction.md](reproduction.md).")
        w("")

    # ------------------------------------------------------------------ numerics
    w("## Numerics and calibration of the runs")
    w("")
    w("Read from each run's `scene.resolved.yaml` (SI units):")
    w("")
    w("| run.dt [s] | far_every | near_every | cutoff [m] | tail | e_s (contact.e_floor) | alpha (contact.floor_tilt_max) [rad] | runs |")
    w("|---|---|---|---|---|---|---|---|")
    combos = {}
    for k, g in G.items():
        for r in g:
            combos.setdefault(numerics(r), {}).setdefault(k, 0)
            combos[numerics(r)][k] += 1
    default_num = numerics(G[heights[0][1]][0]) if heights else None
    for c, ks in sorted(combos.items(), key=lambda t: -sum(t[1].values())):
        w("| " + " | ".join(str(x) for x in c) + f" | {sum(ks.values())}: " + ", ".join(f"`{k}`" for k in sorted(ks)) + " |")
    w("")
    w("far_every and near_every 0 mean the model's automatic choice (README, multiple time stepping).")
    w("")

    claims = []

    def claim(cid, text, paper, ours, tol, ok, evidence=""):
        claims.append({"id": cid, "text": text, "paper": paper, "ours": ours, "tol": tol, "ok": ok, "ev": evidence})

    # ------------------------------------------------------------------ Fig. 3
    def fig3_stats(g):
        rows = [fig3_of(r) for r in g]
        return rows, ms([x[0] for x in rows]), ms([x[1] for x in rows]), all(x[2] for x in rows)

    if "fig3" in G:
        rows, sig, kur, fit_ok = fig3_stats(G["fig3"])
        bad = [f"seed {r['seed']}: " + "; ".join(x[3]) for r, x in zip(G["fig3"], rows) if not x[2]]
        gauss = fit_ok and kur[0] is not None and abs(kur[0] - 3) <= FIG3_KURT
        claim("fig3_gaussian", "Fig. 3: the v_x, v_y PDFs of one bead are Gaussian", "Gaussian (kurtosis 3)",
              f"kurtosis {pm(kur, 2)}; sigma {pm(sig, 2)} cm/s; fits {'pass' if fit_ok else 'FAIL'} the moment check",
              f"every fit passes (|fit mean - mean| <= {FIT_MEAN} std, |fit sigma / std - 1| <= {FIT_SIGMA}, "
              f"or the run's fit_ok) and |kurtosis - 3| <= {FIG3_KURT}", gauss,
              ("fits that fail: " + " | ".join(bad) + ". ") if bad else
              f"kurtosis per seed: {', '.join(f(x[1], 2) for x in rows)}.")
        if "extras/printed/fig3" in G:
            _, psig, pkur, pok = fig3_stats(G["extras/printed/fig3"])
            rel_w = sig[0] / psig[0] - 1 if sig[0] and psig[0] else None
            claim("fig3_width", "Fig. 3: the calibration keeps the width of the printed (e_s, alpha) (Sec. II B)",
                  f"sigma of the printed pair: {pm(psig, 2)} cm/s (kurtosis {pm(pkur, 2)})",
                  f"{pm(sig, 2)} cm/s ({'+' if rel_w and rel_w > 0 else ''}{f(100 * rel_w if rel_w is not None else None, 1)} %)",
                  f"within {100 * FIG3_WIDTH:.0f} %", rel_w is not None and abs(rel_w) <= FIG3_WIDTH,
                  f"sigma per seed: {', '.join(f(x[0], 2) for x in rows)} cm/s against "
                  f"{', '.join(f(fig3_of(r)[0], 2) for r in G['extras/printed/fig3'])} cm/s.")

    # ------------------------------------------------------------------ Fig. 4
    f4 = [(b, G.get(f"fig4/B={b}G")) for b in (30, 100, 300)]
    if all(g for _, g in f4):
        eps = [(b, ms([r["s"]["last_2s"]["epsilon"] for r in g])) for b, g in f4]
        order = all(eps[i][1][0] < eps[i + 1][1][0] for i in range(2))
        claim("fig4_order", "Fig. 4: gas, then quasi-elastic, then crystal as B rises (epsilon = E_m / E_k, Eq. 7-8)",
              "epsilon rises with B (the paper's fields are not stated; we take 30, 100, 300 G)",
              ", ".join(f"{b} G: {pm(e, 2)}" for b, e in eps), "epsilon(30 G) < epsilon(100 G) < epsilon(300 G)", order)

    # ------------------------------------------------------------------ Figs. 6-8
    thr = None
    if heights:
        xi = G[heights[0][1]][0]["s"]["parameters"]["sandpaper_thickness_m"] / 1e-3
        thr = xi + 1 + math.sqrt(3) / 2
        below = [(h, g) for h, _, g in heights if h < 1.95 - 1e-6]
        devs = []
        for h, g in below:
            for key, eq in (("dz", "eq9_dz"), ("drho", "eq9_drho")):
                m = stat(g, key)[0]
                e = structure_of(g[0])[eq]
                if m is not None and e is not None:
                    devs.append((abs(m - e), h, key))
        if devs:
            worst = max(devs)
            claim("fig6_eq9", "Fig. 6: d_z, d_rho follow Eq. 9 below h/a = 1.95", "Eq. 9",
                  f"largest |mean - Eq. 9| = {worst[0]:.3f} ({worst[2]} at h/a = {worst[1]:.2f}), over {len(below)} heights",
                  f"<= {TOL_EQ9} at every height", worst[0] <= TOL_EQ9)
        above = [(h, g) for h, _, g in heights if h >= 1.95]
        for h, g in above:
            dz, dr = stat(g, "tb_dz"), stat(g, "tb_drho")
            ok = dz[0] is not None and abs(dz[0] - math.sqrt(3) / 2) <= TOL_TRIANGLE and abs(dr[0] - 0.5) <= TOL_TRIANGLE
            claim(f"fig6_triangle_h{h:.2f}", f"Fig. 6 at h/a = {h:.2f}: the free triangle, on the top-bottom contacts",
                  "dz/a = 0.866, drho/a = 0.5", f"dz/a = {pm(dz)}, drho/a = {pm(dr)} ({pm(stat(g, 'tb_pairs'), 0)} pairs)",
                  f"each within {TOL_TRIANGLE}", ok)
        h0, _, g0 = heights[0]
        nc0 = stat(g0, "N_c")
        claim("fig7_crystal", f"Fig. 7: N_c = 1 in the crystal (h/a = {h0:.2f})", "1", pm(nc0, 2),
              f"in {NC_CRYSTAL[0]}-{NC_CRYSTAL[1]}", inside(nc0[0], *NC_CRYSTAL))
        buck = [(h, g) for h, _, g in heights if 1.5 <= h < 1.95]
        for key, name in (("N_c", "(a) components of the contact graph (window mean)"),
                          ("N_c_fl", "(b) components of the floor-lid contacts (final snapshot)"),
                          ("N_c_seg", "(c) segments between branch beads (final snapshot)")):
            if not buck:
                break
            vals = [(stat(g, key), h, g) for h, g in buck]
            vals = [v for v in vals if v[0][0] is not None]
            if not vals:
                continue
            (mx, hx, gx) = max(vals, key=lambda v: v[0][0])
            ok = inside(mx[0], *NC_PEAK) and NC_PEAK_H[0] - 1e-9 <= hx <= NC_PEAK_H[1] + 1e-9
            claim(f"fig7_peak_{key}", f"Fig. 7: N_c peaks near 5 in the labyrinths, N_c {name}", "about 5, at h/a 1.6-1.8",
                  f"largest {pm(mx, 2)} at h/a = {hx:.2f}, {kind_of(gx)}",
                  f"in {NC_PEAK[0]:g}-{NC_PEAK[1]:g}, at h/a {NC_PEAK_H[0]}-{NC_PEAK_H[1]}", ok,
                  "per height: " + ", ".join(f"{h:.2f}: {f(v[0], 2)}" for v, h, _ in vals) + ".")
            top = hgroup.get(2.0)
            if top:
                t = stat(top, key)
                claim(f"fig7_triangles_{key}", f"Fig. 7: N_c tends to 3 for the triangles (h/a = 2.0), N_c {name}", "3",
                      f"{pm(t, 2)}, {kind_of(top)}", f"in {NC_TRI[0]}-{NC_TRI[1]}", inside(t[0], *NC_TRI))
        g18 = hgroup.get(1.8)
        if g18:
            p2, ratio, lid = stat(g18, "p2dev"), stat(g18, "ratio"), stat(g18, "lid")
            claim("fig8_peak2", "Fig. 8 at h/a = 1.8: g(rho)'s second peak at 2 d_rho (zigzag chains; stars: sqrt(3) d_rho)",
                  "2 d_rho", f"peak - 2 d_rho = {pm(p2)} a, {kind_of(g18)}", f"within {TOL_P2} a",
                  p2[0] is not None and abs(p2[0]) <= TOL_P2)
            claim("fig8_ratio", "Sec. IV at h/a = 1.8: g(rho)'s first peak about 4 times its second", "about 4",
                  pm(ratio, 2), f"in {RATIO[0]:g}-{RATIO[1]:g}", inside(ratio[0], *RATIO))
            claim("fig5_lid", "Fig. 1(b), Fig. 5 at h/a = 1.8: chains touching floor and lid in turn",
                  "lid fraction 1/2 (stars 1/4)", f"lid fraction {pm(lid)}, star fraction {pm(stat(g18, 'star_f'), 2)}",
                  f">= {LID_CHAINS:.3f}", lid[0] is not None and lid[0] >= LID_CHAINS)
        top = hgroup.get(2.0)
        if top:
            u = stat(top, "upright")
            claim("fig9_upright", "Sec. III at h/a = 2.0: every bead in an upright triangle", "1",
                  f"upright fraction {pm(u)}", f">= {UPRIGHT:.3f}", u[0] is not None and u[0] >= UPRIGHT)
        # The crossover: where the upright fraction crosses 1/2, each seed's own curve.
        hs = [h for h, _, _ in heights]
        mean_u = [stat(g, "upright")[0] for _, _, g in heights]
        per_seed = []
        for s in seeds:
            us = []
            for _, _, g in heights:
                r = next((r for r in g if r["seed"] == s), None)
                us.append(structure_of(r)["upright"] if r else None)
            c = crossing(hs, us)
            if c is not None:
                per_seed.append(c)
        cm = ms(per_seed)
        mean_c = crossing(hs, mean_u)
        k = next((i for i in range(len(hs) - 1) if mean_u[i] is not None and mean_u[i + 1] is not None
                  and mean_u[i] < 0.5 <= mean_u[i + 1]), None)
        used = hs[k:k + 2] if k is not None else []
        claim("crossover", "Sec. III: the crossover to upright triangles at the free-triangle threshold",
              f"h/a = {thr:.3f} (xi/a + 1 + sqrt(3)/2; the paper: 1.95)",
              f"upright fraction crosses 1/2 at h/a = {pm(cm)} ({cm[2]} seeds; mean curve {f(mean_c)}), "
              f"between h/a = {' and '.join(f'{h:.2f}' for h in used) or '—'} (mean curve)",
              f"within {TOL_CROSS}", cm[0] is not None and abs(cm[0] - thr) <= TOL_CROSS,
              "upright fraction per height: " + ", ".join(f"{h:.2f}: {pm(stat(g, 'upright'), 2)}" for h, _, g in heights if h >= 1.8) + ".")
        tg = heights[-1][2]
        tp, mesh = stat(tg, "top_peak"), structure_of(tg[0])["mesh"]
        claim("fig8_top", f"Fig. 8: the top beads' g(rho) peaks at the mesh s of Eq. 10 (h/a = {heights[-1][0]:.2f})",
              f"s/a = {f(mesh, 2)}", pm(tp, 2), f"within {TOL_MESH}", tp[0] is not None and mesh and abs(tp[0] - mesh) <= TOL_MESH)

    # ------------------------------------------------------------------ Figs. 9-10
    if "fig9_10" in G:
        g = G["fig9_10"]
        gp = ms([r["s"]["analysis"].get("g_rho", {}).get("top_first_peak_over_a") for r in g])
        mesh = g[0]["s"]["analysis"].get("g_rho", {}).get("eq10_mesh_over_a")
        claim("fig8_ideal", "Fig. 8: the idealized system's top beads on the mesh s of Eq. 10", f"s/a = {f(mesh, 2)}",
              pm(gp, 2), f"within {TOL_MESH}", gp[0] is not None and mesh and abs(gp[0] - mesh) <= TOL_MESH)
        cons = [theta_contrast(r) for r in g]
        cons = [c for c in cons if c]
        if cons:
            per = [ms([c[k] for c in cons]) for k in range(6)]
            claim("fig10_theta", "Fig. 10b: six theta peaks at multiples of 60 deg (herringbone domains)",
                  "peaks at 0, 60, ..., 300 deg",
                  "peak / higher trough: " + ", ".join(f"{60 * k}: {pm(p, 1)}" for k, p in enumerate(per)),
                  f"every peak (+-{THETA_HALF:g} deg) >= {THETA_CONTRAST:g} x its higher neighbouring trough (30 deg away)",
                  all(p[0] is not None and p[0] >= THETA_CONTRAST for p in per),
                  "wedges per domain (0/1/2) in each seed: " +
                  ", ".join("/".join(f"{x:.0f}" for x in d) + " %" for d in map(domain_shares, g) if d) + ".")
        om = ms([r["s"]["analysis"].get("theta", {}).get("opening_mean_deg") for r in g])
        if om[0] is not None:
            v = (180 - om[0], om[1], om[2])
            claim("sec5_opening", "Sec. V: the wedges open at roughly 75 deg", "about 75 deg",
                  f"V interior angle (180 - opening_deg) {pm(v, 1)} deg", f"within {TOL_OPENING:g} deg",
                  abs(v[0] - 75) <= TOL_OPENING,
                  "interior angle per seed: " + ", ".join(
                      f(180 - o, 1) for o in (r["s"]["analysis"].get("theta", {}).get("opening_mean_deg") for r in g)
                      if o is not None) + " deg.")

    # ------------------------------------------------------------------ ramp rate
    ramp = [("slow", G.get("extras/ramp_slow")), ("figure", hgroup.get(1.8)), ("fast", G.get("extras/ramp_fast")),
            ("quench", G.get("extras/ramp_quench"))]
    ramp = [(n, g) for n, g in ramp if g]

    def rate_label(n, g):
        if n == "figure":
            return "the figure run"
        return g[0]["info"]["what"].split(", ", 1)[1]

    if len(ramp) == 4:
        types = [kind_of(g) for _, g in ramp]
        claim("ramp_rate", "Sec. III at h/a = 1.8: the ramp rate does not modify the type of phase",
              "the same phase at every rate", "; ".join(f"{rate_label(n, g)}: {t}" for (n, g), t in zip(ramp, types)),
              "one type at every rate", len(set(types)) == 1 and types[0] != "—")

    # ------------------------------------------------------------------ claims table
    w("## The paper's claims")
    w("")
    w("| claim | paper | ours | tolerance | verdict |")
    w("|---|---|---|---|---|")
    for c in claims:
        w(f"| {c['text']} | {c['paper']} | {c['ours']} | {c['tol']} | {'yes' if c['ok'] else '**no**'} |")
    met = sum(1 for c in claims if c["ok"])
    w("")
    w(f"{met} of {len(claims)} claims met.")
    w("")
    failed = [c for c in claims if not c["ok"]]
    if failed:
        w("## Where a claim is not met")
        w("")
        for c in failed:
            w(f"**{c['text']}** (`{c['id']}`): ours {c['ours']}; the tolerance is {c['tol']}. {c['ev']}".rstrip())
            w("")
            w(why.get(c["id"], f"Why: not written yet (`{why_rel}`, section `## {c['id']}`)."))
            w("")

    # ------------------------------------------------------------------ per height
    if heights:
        w("## Figs. 5-8 per height")
        w("")
        w("Window means of `analysis.structure` and `g_rho` (the last 2 s of each run, or the reduced scene's window); "
          "N_c (b) and (c) and the type's evidence from each seed's final snapshot (`tools/chain_segments.py`). "
          "Type: triangles (upright fraction >= 1/3), monolayer (N_c < 1.2: beads apart), stars (star fraction >= 1/2, "
          f"or second peak below 2 d_rho - {TOL_P2} a with lid fraction < 1/3), chains (lid fraction >= 1/3 and second "
          f"peak within {TOL_P2} a of 2 d_rho), else mixed.")
        w("")
        w("| h/a | n | d_z/a | Eq. 9a | d_rho/a | Eq. 9b | lid | star_f | upright | N_c (a) | N_c (b) floor-lid | N_c (c) segments | p2 - 2 d_rho [a] | ratio | type |")
        w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for h, _, g in heights:
            m0 = structure_of(g[0])
            w(f"| {h:.2f} | {len(g)} | {pm(stat(g, 'dz'))} | {f(m0['eq9_dz'])} | {pm(stat(g, 'drho'))} | {f(m0['eq9_drho'])} | "
              f"{pm(stat(g, 'lid'))} | {pm(stat(g, 'star_f'), 2)} | {pm(stat(g, 'upright'), 2)} | {pm(stat(g, 'N_c'), 2)} | "
              f"{pm(stat(g, 'N_c_fl'), 2)} | {pm(stat(g, 'N_c_seg'), 2)} | {pm(stat(g, 'p2dev'))} | {pm(stat(g, 'ratio'), 2)} | {kind_of(g)} |")
        w("")
        tall = [(h, g) for h, _, g in heights if h >= 1.95]
        if tall:
            w("Fig. 6 above h/a = 1.95 from the top-bottom (floor-lid) contacts of the final snapshots, against the "
              "free triangle's dz/a = sqrt(3)/2 = 0.866 and drho/a = 1/2 (the window means above average over every "
              "contact, the flat bottom-bottom one of a triangle included):")
            w("")
            w("| h/a | top-bottom pairs | dz/a | drho/a |")
            w("|---|---|---|---|")
            for h, g in tall:
                w(f"| {h:.2f} | {pm(stat(g, 'tb_pairs'), 0)} | {pm(stat(g, 'tb_dz'))} | {pm(stat(g, 'tb_drho'))} |")
            w("")

    # ------------------------------------------------------------------ extras
    def struct_row(label, g):
        return (f"| {label} | {len(g)} | {pm(stat(g, 'lid'))} | {pm(stat(g, 'star_f'), 2)} | {pm(stat(g, 'upright'), 2)} | "
                f"{pm(stat(g, 'N_c'), 2)} | {pm(stat(g, 'N_c_fl'), 2)} | {pm(stat(g, 'N_c_seg'), 2)} | {pm(stat(g, 'p2dev'))} | "
                f"{pm(stat(g, 'ratio'), 2)} | {kind_of(g)} |")

    head = ("| {} | n | lid | star_f | upright | N_c (a) | N_c (b) | N_c (c) | p2 - 2 d_rho [a] | ratio | type |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|")
    if len(ramp) > 1:
        w("## The ramp rate at h/a = 1.8")
        w("")
        w(head.format("field"))
        for n, g in ramp:
            w(struct_row(rate_label(n, g), g))
        w("")
    printed = [(h, G.get(f"extras/printed/h={h:.2f}mm"), hgroup.get(h)) for h in (1.6, 1.8, 2.0)]
    printed = [p for p in printed if p[1]]
    if printed:
        pe = G_num = numerics(printed[0][1][0])
        w("## The printed (e_s, alpha) beside the defaults")
        w("")
        same = default_num is not None and pe[5:] == default_num[5:]
        w(f"The printed pair: e_s = {G_num[5]}, alpha = {G_num[6]} rad; the defaults of these runs: e_s = "
          f"{default_num[5] if default_num else '—'}, alpha = {default_num[6] if default_num else '—'} rad"
          + (" — the same pair, so the two rows of each height repeat one another." if same else "."))
        w("")
        w(head.format("h/a, calibration"))
        for h, gp, gd in printed:
            if gd:
                w(struct_row(f"{h:.1f}, defaults", gd))
            w(struct_row(f"{h:.1f}, printed pair", gp))
        w("")
        if "extras/printed/fig3" in G and "fig3" in G:
            for label, g in (("defaults", G["fig3"]), ("printed pair", G["extras/printed/fig3"])):
                rows = [fig3_of(r) for r in g]
                w(f"- Fig. 3, {label}: sigma {pm(ms([x[0] for x in rows]), 2)} cm/s, kurtosis "
                  f"{pm(ms([x[1] for x in rows]), 2)}, fits {'pass' if all(x[2] for x in rows) else 'fail'} ({len(g)} seeds)")
            w("")
    pn, d18 = G.get("extras/paper_numerics/h=1.80mm"), hgroup.get(1.8)
    if pn and d18:
        w("## The paper's numerics beside the defaults at h/a = 1.8")
        w("")
        c = numerics(pn[0])
        w(f"The paper's numerics: run.dt {c[0]} s, far_every {c[1]}, cutoff {c[3]} m, tail {c[4]}; the defaults' in the "
          "numerics table above. Shift = (paper's - defaults) / sqrt(SE_paper^2 + SE_defaults^2).")
        w("")
        w("| observable | defaults | paper's numerics | shift [combined SE] |")
        w("|---|---|---|---|")
        shifts = []
        for key, name in (("lid", "lid fraction"), ("star_f", "star fraction"), ("N_c", "N_c (a)"), ("N_c_fl", "N_c (b)"),
                          ("N_c_seg", "N_c (c)"), ("p2dev", "p2 - 2 d_rho [a]"), ("ratio", "g ratio"), ("dz", "d_z/a"),
                          ("drho", "d_rho/a")):
            x, y = stat(d18, key), stat(pn, key)
            s = None
            if x[0] is not None and y[0] is not None:
                se = math.hypot(x[1] if math.isfinite(x[1] or float("nan")) else 0, y[1] if math.isfinite(y[1] or float("nan")) else 0)
                s = (y[0] - x[0]) / se if se > 0 else (0.0 if y[0] == x[0] else float("inf"))
                shifts.append(abs(s))
            w(f"| {name} | {pm(x)} | {pm(y)} | {f(s, 1)} |")
        w("")
        w(f"Every shift within {SHIFT_SE:g} combined standard errors: {'yes' if shifts and max(shifts) <= SHIFT_SE else 'no'}"
          f" (largest {f(max(shifts) if shifts else None, 1)}); type {kind_of(d18)} with the defaults, {kind_of(pn)} with the paper's numerics.")
        w("")

    # ------------------------------------------------------------------ figures
    w("## Figures")
    w("")
    if heights:
        w("Fig. 5 (seed 1 of each height; " + ("the whole 20 mm cell" if a.reduced else "the 30 mm x 30 mm window at the centre of the 60 mm cell")
          + "), every panel on one colour scale: the bead centre's height over the cell bottom, from a/2 (on the floor) "
          "to h_max - a/2 (at the lid of the tallest cell), as the colour bar shows.")
        w("")
        def grid(panels):
            panels = [(c, p) for c, p in panels if os.path.exists(os.path.join(a.img, p))]
            for k in range(0, len(panels), 4):
                row = panels[k:k + 4]
                w("| " + " | ".join(c for c, _ in row) + " |")
                w("|" + "---|" * len(row))
                w("| " + " | ".join(f"![{c}]({rel}/{p})" for c, p in row) + " |")
                w("")

        grid([(f"h/a = {h:.2f}", f"fig5_h{h:.1f}.png" if abs(h - round(h, 1)) < 1e-9 else f"fig5_h{h:.2f}.png")
              for h, _, _ in heights])
        if os.path.exists(os.path.join(a.img, "fig5_printed_h1.8.png")):
            pr = G.get("extras/printed/h=1.80mm")
            es = numerics(pr[0])[5:] if pr else ("—", "—")
            w(f"At h/a = 1.8, the defaults beside the printed (e_s, alpha) = ({es[0]}, {es[1]}), on the same scale:")
            w("")
            grid([("h/a = 1.80, defaults", "fig5_h1.8.png"), ("h/a = 1.80, printed (e_s, alpha)", "fig5_printed_h1.8.png")])
    imgs = [("fig1_top.png", "Fig. 1(b) top view, h = 1.8 mm"), ("fig1_side.png", "Fig. 1(b) side view"),
            ("fig3.png", "Fig. 3"), ("fig4_B30G.png", "Fig. 4, B = 30 G"), ("fig4_B100G.png", "Fig. 4, B = 100 G"),
            ("fig4_B300G.png", "Fig. 4, B = 300 G"), ("fig6.png", "Fig. 6"), ("fig7.png", "Fig. 7"), ("fig8.png", "Fig. 8"),
            ("fig9_domains.png", "Fig. 9: idealized system, coloured by herringbone domain"), ("fig10.png", "Fig. 10b")]
    for name, cap in imgs:
        if os.path.exists(os.path.join(a.img, name)):
            w(f"**{cap}**")
            w("")
            w(f"![{cap}]({rel}/{name})")
            w("")

    # ------------------------------------------------------------------ the runs
    w("## The runs")
    w("")
    w("Each point's command (OUT is the run folder; the seeds as listed): the scene in the repository plus its "
      "`--set` arguments, as each run's `reproduce.json` records.")
    w("")
    w("| point | seeds | command |")
    w("|---|---|---|")
    for k, g in sorted(G.items()):
        cmd = g[0]["info"]["command"].replace(f"seed={g[0]['seed']}", "seed=S").replace(f"run.seed={g[0]['seed']}", "run.seed=S")
        w(f"| `{k}` | {', '.join(str(r['seed']) for r in g)} | `{cmd}` |")
    w("")

    # ------------------------------------------------------------------ tried and dropped
    w("## Tried and dropped")
    w("")
    w("- Fig. 10 judged by the mean angle of each 60-degree sector: a uniform distribution puts those means at the "
      "sector centres too, so the verdict now asks each peak to stand above its troughs.")
    w("- Fig. 6 above h/a = 1.95 from every contact: it averages the flat bottom-bottom contact of a triangle in, so "
      "the free-triangle lines are now compared with the top-bottom contacts alone.")
    w("- One seed per point: the differences that decide several verdicts (N_c, the crossover) are of the size of "
      "the scatter between seeds, so every point now has several seeds and its standard error.")
    w("- The crossover as the first height with any upright triangle: it depends on the height step, so it is now "
      "where the upright fraction crosses 1/2, interpolated, per seed.")
    w("")

    # ------------------------------------------------------------------ wall time (last: a check may ignore it)
    w("## Wall time")
    w("")
    calls = []
    cj = os.path.join(a.runs, "calls.jsonl")
    if os.path.exists(cj):
        for line in open(cj):
            try:
                calls.append(json.loads(line))
            except ValueError:
                pass
    for c in calls:
        if "started" in c:
            w(f"- {c['started']}: `tools/reproduce.sh {' '.join(c['argv'])}`, {c['jobs']} jobs x {c['threads']} thread(s) "
              f"on {c['cores']} cores: {c['runs_made']} runs made, {c['runs_reused']} reused, runs {c['wall_s']:.0f} s"
              + (" (stopped)" if c.get("stopped") else ""))
        elif "total_wall_s" in c:
            w(f"  - with the pictures, plots and report: {c['total_wall_s']:.0f} s")
    w("")
    w("| point | seeds | wall time per run [s] (mean) | starts (1, more after a resume) |")
    w("|---|---|---|---|")
    tot = 0.0
    for k, g in sorted(G.items()):
        ws = [r["info"].get("wall_s", 0.0) for r in g]
        tot += sum(ws)
        w(f"| `{k}` | {len(g)} | {sum(ws) / len(ws):.1f} | {max(r['info'].get('starts', 1) for r in g)} |")
    w("")
    w(f"Sum of the runs' wall times: {tot:.0f} s (with one thread a run, the core time they took when each had a core).")
    if a.note:
        w("")
        w(a.note)
    w("")
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    tmp = a.out + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("\n".join(L))
    os.replace(tmp, a.out)
    print(a.out)


if __name__ == "__main__":
    main()
