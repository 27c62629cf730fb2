#!/usr/bin/python3
"""Plots of the paper's Figs. 3, 6, 7, 8 and 10 from magbeads run folders (matplotlib, Debian's
python3-matplotlib; run with /usr/bin/python3), with error bars between seeds.

    tools/plot_figures.py -o OUTDIR RUN_OR_FOLDER...

Each argument is a run folder (summary.json plus the CSV files of its scene's analysis:
section) or any folder holding run folders at any depth (a `magbeads sweep` output,
tools/reproduce.sh's run folder or a part of it); unfinished runs (*.partial) are skipped.
Runs that differ only in run.seed are one point: its value is the mean over the seeds and its
error bar the standard error between them (sample std / sqrt(n)).  Points that differ only in
the cell height are one series of Figs. 6-7.  Every run feeds the figures its files allow:
  velocity_pdf.csv  -> fig3.png   PDFs of v_x, v_y (mean over seeds, log scale) with the Gaussian
                                  of the mean fitted sigma
  structure.csv     -> fig6.png   d_z/a, d_rho/a vs h/a with Eq. 9 and the free-triangle lines,
                                  and above h/a = 1.95 those of the top-bottom contacts alone
                       fig7.png   N_c vs h/a: components of the contact graph (window mean), of
                                  the floor-lid contacts and segments between branch beads
                                  (final snapshots, tools/chain_segments.py)
  g_rho.csv         -> fig8.png   g(rho) stacked by h/a (shift 4), band: standard error between seeds
  theta.csv         -> fig10.png  polar distribution of theta per herringbone domain
Idealized runs (init.kind idealized) go into Fig. 8 as "idealized" and into Fig. 10; they are
left out of Figs. 6-7.  Axes span the data.  Prints the PNG files it wrote, and exits 1 when the
runs given allow none of them.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chain_segments  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for k in rows[0].keys() if rows else []:
        vals = []
        for r in rows:
            try:
                vals.append(float(r[k]))
            except (TypeError, ValueError):
                vals.append(float("nan"))
        cols[k] = np.array(vals)
    return cols


def find_runs(paths):
    dirs = []
    for p in paths:
        if not os.path.isdir(p):
            sys.exit(f"plot_figures: {p}: no such folder")
        found = []
        for d, subs, files in os.walk(p):
            subs[:] = sorted(s for s in subs if not s.endswith(".partial") and s not in ("snapshots", "logs"))
            if "summary.json" in files:
                found.append(d)
                subs[:] = []
        if not found:
            sys.exit(f"plot_figures: {p}: neither a run folder (summary.json) nor a folder of runs")
        dirs += found
    out = []
    for r in dirs:
        with open(os.path.join(r, "summary.json")) as f:
            s = json.load(f)
        if s.get("status", "ok") != "ok":
            continue
        rp = os.path.join(r, "scene.resolved.yaml")
        resolved = open(rp).read() if os.path.exists(rp) else ""
        info = {}
        if os.path.exists(os.path.join(r, "reproduce.json")):
            with open(os.path.join(r, "reproduce.json")) as f:
                info = json.load(f)
        s["_dir"] = r
        s["_idealized"] = "kind: idealized" in resolved
        s["_what"] = info.get("what")
        prm = dict(s.get("parameters", {}))
        prm.pop("seed", None)
        # The point: everything but the seed; the series: everything but the seed and the height.
        # tools/reproduce.sh's point name keeps apart runs of the same scene made for two purposes.
        group = info.get("group", "")
        s["_point"] = json.dumps(prm, sort_keys=True) + resolved_without_seed(resolved) + group
        prm.pop("h_m", None)
        s["_series"] = json.dumps(prm, sort_keys=True) + str(s["_idealized"]) + re.sub(r"h=[0-9.]+mm", "", group)
        out.append(s)
    return out


def resolved_without_seed(text):
    return "\n".join(line for line in text.splitlines() if not line.strip().startswith(("seed:", "threads:")))


def points(runs):
    """Runs grouped by point, each group sorted by seed."""
    g = {}
    for r in runs:
        g.setdefault(r["_point"], []).append(r)
    return [sorted(v, key=lambda r: r["parameters"].get("seed", 0)) for v in g.values()]


def mse(vals):
    v = np.array([x for x in vals if x is not None and np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return np.nan, np.nan
    return v.mean(), (v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else 0.0)


def h_over_a(run):
    return run["parameters"]["h_m"] / 1e-3


def xi_over_a(run):
    return run["parameters"].get("sandpaper_thickness_m", 85e-6) / 1e-3


def eq9(h, xi):
    dz = h - xi - 1.0
    drho = math.sqrt(1.0 - dz * dz) if abs(dz) <= 1 else float("nan")
    return dz, drho


def label_of(group):
    r = group[0]
    what = r.get("_what")
    base = what if what else os.path.basename(os.path.dirname(r["_dir"].rstrip("/"))) or r["_dir"]
    return f"{base} ({len(group)} seed{'s' if len(group) > 1 else ''})"


def fig3(runs, out):
    groups = [g for g in points(runs) if os.path.exists(os.path.join(g[0]["_dir"], "velocity_pdf.csv"))]
    if not groups:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(5.5, 6.5), sharex=True)
    vmax = 0.0
    ylo, yhi = [np.inf, np.inf], [0.0, 0.0]
    for k, g in enumerate(groups):
        cs = [read_csv(os.path.join(r["_dir"], "velocity_pdf.csv")) for r in g]
        v = cs[0]["v_m_per_s"] * 100  # cm/s
        for ax, comp in zip(axes, ("vx", "vy")):
            pdf = np.array([c[f"pdf_{comp}_s_per_m"] / 100 for c in cs])  # per cm/s
            m = pdf.mean(axis=0)
            se = pdf.std(axis=0, ddof=1) / math.sqrt(len(cs)) if len(cs) > 1 else np.zeros_like(m)
            keep = m > 0
            if keep.any():
                vmax = max(vmax, np.abs(v[keep]).max())
                i = 0 if comp == "vx" else 1
                ylo[i], yhi[i] = min(ylo[i], m[keep].min()), max(yhi[i], m[keep].max())
            ax.errorbar(v[keep], m[keep], yerr=np.minimum(se[keep], 0.99 * m[keep]), fmt="o", ms=3, mfc="none",
                        color=f"C{k}", elinewidth=0.6, label=label_of(g))
            vp = [r["analysis"]["velocity_pdf"][comp] for r in g]
            sig = mse([x.get("fit_sigma_m_per_s") for x in vp])[0]
            mu = mse([x.get("fit_mean_m_per_s") for x in vp])[0]
            kur = mse([x.get("kurtosis") for x in vp])[0]
            if np.isfinite(sig) and sig > 0:
                s, mu = sig * 100, (mu if np.isfinite(mu) else 0.0) * 100
                ax.semilogy(v, np.exp(-0.5 * ((v - mu) / s) ** 2) / (s * math.sqrt(2 * math.pi)), "--", lw=1,
                            color=f"C{k}", label=f"Gaussian, mean fitted sigma {s:.2f} cm/s; kurtosis {kur:.1f}")
    for i, (ax, comp) in enumerate(zip(axes, ("v_x", "v_y"))):
        ax.set_yscale("log")
        ax.set_ylabel(f"PDF of ${comp}$ [s/cm]")
        if yhi[i] > 0:
            ax.set_ylim(0.3 * ylo[i], 3 * yhi[i])
        ax.legend(fontsize=6)
    if vmax > 0:
        axes[1].set_xlim(-1.1 * vmax, 1.1 * vmax)
    axes[1].set_xlabel("velocity [cm/s]")
    axes[0].set_title("Fig. 3: horizontal velocity PDFs, N = 1, B = 0")
    fig.tight_layout()
    path = os.path.join(out, "fig3.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def snapshot_measures(r):
    if "_snap" not in r:
        p = os.path.join(r["_dir"], "snapshots", "final.xyz")
        r["_snap"] = chain_segments.measures(p, xi_over_a(r) * 1e-3) if os.path.exists(p) else {}
    return r["_snap"]


def series(runs):
    """The Figs. 6-7 series: {series: [(h/a, group), ...]} of the runs with structure, sorted by
    h, only series with two heights or more."""
    out = {}
    for g in points(runs):
        if g[0]["_idealized"] or not g[0].get("analysis", {}).get("structure"):
            continue
        out.setdefault(g[0]["_series"], []).append((h_over_a(g[0]), g))
    return [sorted(v, key=lambda t: t[0]) for v in out.values() if len(v) >= 2]


def series_label(s, k):
    what = s[0][1][0].get("_what") or ""
    return "defaults" if k == 0 else (what.split(", ", 1)[1] if ", " in what else f"series {k + 1}")


def fig6(runs, out):
    ss = series(runs)
    if not ss:
        return None
    ss.sort(key=lambda s: -len(s))
    fig, ax = plt.subplots(figsize=(5.5, 5))
    hs = [h for s in ss for h, _ in s]
    xi = xi_over_a(ss[0][0][1][0])
    hh = np.linspace(min(hs) - 0.05, max(hs) + 0.05, 400)
    thr = xi + 1 + math.sqrt(3) / 2
    below = hh <= thr
    ax.plot(hh[below], [eq9(h, xi)[0] for h in hh[below]], "k-", lw=2.5, label="Eq. 9a $d_z/a$")
    ax.plot(hh[below], [eq9(h, xi)[1] for h in hh[below]], "k-", lw=1, label="Eq. 9b $d_\\rho/a$")
    ax.axhline(math.sqrt(3) / 2, color="k", ls="--", lw=2.5, label="free triangle $\\sqrt{3}/2$")
    ax.axhline(0.5, color="k", ls="--", lw=1, label="free triangle $1/2$")
    ax.axvline(thr, color="0.6", ls=":", lw=1)
    for k, s in enumerate(ss):
        lab = series_label(s, k)
        for key, fmt, name in (("dz_over_a", "o", "$d_z/a$"), ("drho_over_a", "s", "$d_\\rho/a$")):
            ms = [mse([r["analysis"]["structure"].get(key) for r in g]) for _, g in s]
            ax.errorbar([h for h, _ in s], [m for m, _ in ms], yerr=[e for _, e in ms], fmt=fmt, ms=4, capsize=2,
                        color=f"C{2 * k + (key == 'drho_over_a')}", label=f"{name}, all contacts ({lab})")
        tall = [(h, g) for h, g in s if h >= 1.95 - 1e-6]
        if tall:
            for key, fmt, name in (("top_bottom_dz_over_a", "^", "$\\Delta z/a$"), ("top_bottom_drho_over_a", "v", "$\\Delta\\rho/a$")):
                ms = [mse([snapshot_measures(r).get(key) for r in g]) for _, g in tall]
                ax.errorbar([h for h, _ in tall], [m for m, _ in ms], yerr=[e for _, e in ms], fmt=fmt, ms=5, capsize=2,
                            mfc="none", color=f"C{2 * k + (key != 'top_bottom_dz_over_a')}", label=f"{name}, top-bottom ({lab})")
    ax.set_xlim(hh[0], hh[-1])
    ax.set_xlabel("$h/a$")
    ax.set_ylabel("$d_z/a$, $d_\\rho/a$")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    ax.set_title("Fig. 6: first-neighbour distances (mean ± s.e. between seeds)")
    fig.tight_layout()
    path = os.path.join(out, "fig6.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig7(runs, out):
    ss = series(runs)
    if not ss:
        return None
    ss.sort(key=lambda s: -len(s))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, s in enumerate(ss):
        lab = series_label(s, k)
        h = [t[0] for t in s]
        m = [mse([r["analysis"]["structure"].get("N_c") for r in g]) for _, g in s]
        ax.errorbar(h, [x for x, _ in m], yerr=[e for _, e in m], fmt="o-", ms=4, capsize=2, color=f"C{3 * k}",
                    label=f"(a) contact graph, window mean ({lab})")
        for j, (key, name, fmt) in enumerate((("N_c_floor_lid", "(b) floor-lid contacts", "s--"),
                                              ("N_c_segments", "(c) segments between branch beads", "^:"))):
            m = [mse([snapshot_measures(r).get(key) for r in g]) for _, g in s]
            ax.errorbar(h, [x for x, _ in m], yerr=[e for _, e in m], fmt=fmt, ms=4, capsize=2, mfc="none",
                        color=f"C{3 * k + j + 1}", label=f"{name}, final snapshot ({lab})")
    ax.axhline(1, color="k", lw=1, label="crystal, $N_c = 1$")
    ax.axhline(3, color="k", ls="--", lw=1, label="triangles, $N_c = 3$")
    ax.axhline(5, color="0.5", ls=":", lw=1, label="the paper's peak, about 5")
    ax.set_xlabel("$h/a$")
    ax.set_ylabel("$N_c$")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=6, loc="upper left")
    ax.set_title("Fig. 7: mean chain length (mean ± s.e. between seeds)")
    fig.tight_layout()
    path = os.path.join(out, "fig7.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig8(runs, out):
    gs = [g for g in points(runs) if os.path.exists(os.path.join(g[0]["_dir"], "g_rho.csv"))]
    ss = series(runs)
    main = {g[0]["_point"] for h, g in (max(ss, key=len) if ss else [])}
    gs = [g for g in gs if g[0]["_idealized"] or g[0]["_point"] in main] or gs
    if not gs:
        return None
    gs.sort(key=lambda g: (not g[0]["_idealized"], h_over_a(g[0])))  # bottom curve first
    top = next((g for g in sorted(gs, key=lambda g: -h_over_a(g[0])) if not g[0]["_idealized"]
                and (g[0]["analysis"].get("structure") or {}).get("triangles")), None)
    fig, ax = plt.subplots(figsize=(6, 1.2 + 0.8 * (len(gs) + 1)))
    shift = 0.0
    cmap = plt.get_cmap("viridis")
    hs = [h_over_a(g[0]) for g in gs if not g[0]["_idealized"]] or [1.0]
    x_hi = 0.0
    for g in gs:
        cs = [read_csv(os.path.join(r["_dir"], "g_rho.csv")) for r in g]
        x = cs[0]["rho_over_a"]
        x_hi = max(x_hi, x[-1])
        arr = np.array([c["g"] for c in cs])
        m = arr.mean(axis=0)
        se = arr.std(axis=0, ddof=1) / math.sqrt(len(cs)) if len(cs) > 1 else np.zeros_like(m)
        h = h_over_a(g[0])
        color = "teal" if g[0]["_idealized"] else cmap((h - min(hs)) / max(max(hs) - min(hs), 1e-9))
        label = "idealized" if g[0]["_idealized"] else f"h/a = {h:.2f}"
        ax.fill_between(x, shift + m - se, shift + m + se, color=color, alpha=0.4, lw=0)
        ax.plot(x, shift + m, color=color, lw=1)
        ax.axhline(shift, color="0.5", ls="--", lw=0.5)
        ax.text(x[-1], shift + 1.0, f"{label} ({len(g)})", fontsize=7, ha="right")
        shift += 4.0
        if g is top:
            t = np.array([c["g_top"] for c in cs])
            if np.isfinite(t).any():
                ax.plot(x, shift + np.nanmean(t, axis=0), color="0.5", lw=1)
                ax.axhline(shift, color="0.5", ls="--", lw=0.5)
                ax.text(x[-1], shift + 1.0, f"top beads, h/a = {h:.2f}", fontsize=7, ha="right")
                shift += 4.0
    s = math.sqrt(math.sqrt(3) * math.pi / (2 * 0.5))  # Eq. 10 at phi = 0.5
    for mlt in (1, math.sqrt(3), 2, math.sqrt(7), 3):
        ax.axvline(mlt * s, color="0.7", lw=0.7)
    ax.set_xlim(0, x_hi)
    ax.set_xlabel("$\\rho/a$")
    ax.set_ylabel("$g(\\rho)$ + 4 k")
    ax.set_title("Fig. 8: g($\\rho$), mean over seeds; lines: hexagonal lattice of mesh s (Eq. 10)", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "fig8.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig10(runs, out):
    gs = [g for g in points(runs) if os.path.exists(os.path.join(g[0]["_dir"], "theta.csv"))]
    if not gs:
        return None
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="polar")
    colors = ("red", "green", "blue")
    drawn = False
    for j, g in enumerate(gs):
        cs = [read_csv(os.path.join(r["_dir"], "theta.csv")) for r in g]
        cs = [c for c in cs if c["theta_count"].sum() > 0]
        if not cs:
            continue
        mid = np.radians(0.5 * (cs[0]["angle_lo_deg"] + cs[0]["angle_hi_deg"]))
        wdt = cs[0]["angle_hi_deg"] - cs[0]["angle_lo_deg"]
        for d in range(3):
            dens = np.array([c[f"theta_domain{d}"] / (c["theta_count"].sum() * wdt) for c in cs])
            m = dens.mean(axis=0)
            se = dens.std(axis=0, ddof=1) / math.sqrt(len(cs)) if len(cs) > 1 else np.zeros_like(m)
            keep = m > 0
            ax.errorbar(mid[keep], m[keep], yerr=se[keep], fmt="os^D"[j % 4], color=colors[d], ms=3, mfc="none",
                        elinewidth=0.6, label=f"domain {d}" if j == 0 else None)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_title(f"Fig. 10b: distribution of $\\theta$ [1/deg], mean ± s.e. over {len(gs[0])} seed(s)", fontsize=9)
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(-0.1, -0.1))
    fig.tight_layout()
    path = os.path.join(out, "fig10.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out", required=True, help="folder for the PNG files")
    ap.add_argument("runs", nargs="+", help="run folders or folders of run folders")
    args = ap.parse_args()
    runs = find_runs(args.runs)
    os.makedirs(args.out, exist_ok=True)
    wrote = []
    for fn in (fig3, fig6, fig7, fig8, fig10):
        p = fn(runs, args.out)
        if p:
            wrote.append(p)
            print(p)
    if not wrote:
        print(f"plot_figures: none of the {len(runs)} run(s) has the files of a figure (velocity_pdf.csv, "
              "structure.csv over two heights or more, g_rho.csv, theta.csv); nothing written", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
