#!/usr/bin/python3
"""Plots of the paper's Figs. 3, 6, 7, 8 and 10 from magbeads run folders (matplotlib, Debian's
python3-matplotlib; run with /usr/bin/python3).

    tools/plot_figures.py -o OUTDIR RUN_OR_SWEEP_DIR...

Each argument is a run folder (summary.json plus the CSV files of its scene's analysis:
section) or a folder of run folders (a `magbeads sweep` output, or tools/reproduce.sh's);
folders are searched for summary.json one level down.  Every run feeds the figures its files
allow:
  velocity_pdf.csv  -> fig3.png   PDFs of v_x, v_y with the Gaussian fit (log scale)
  structure         -> fig6.png   d_z/a, d_rho/a vs h/a with Eq. 9 and the free-triangle lines
                       fig7.png   N_c vs h/a with the crystal (1) and triangle (3) lines
                       (summary.json's analysis.structure, window means; for a sweep's run
                       without it, the final snapshot's values in the sweep's sweep.csv)
  g_rho.csv         -> fig8.png   g(rho) stacked by h/a (shift 4), envelopes, hexagonal distances
  theta.csv         -> fig10.png  polar distribution of theta, coloured by herringbone domain
Idealized runs (init.kind idealized) go into Fig. 8 as "idealized" and into Fig. 10; they are
left out of Figs. 6-7.  Prints the PNG files it wrote; exits with 2, writing nothing, when the
runs have what no figure needs (scenes without an analysis: section, outside a sweep).
"""
import argparse
import csv
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

XI_OVER_A = 0.085  # sandpaper thickness / bead diameter (Sec. II B)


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
    runs = []
    for p in paths:
        if os.path.isfile(os.path.join(p, "summary.json")):
            runs.append(p)
            continue
        if not os.path.isdir(p):
            sys.exit(f"plot_figures: {p}: no such folder")
        sub = sorted(os.path.join(p, d) for d in os.listdir(p) if os.path.isfile(os.path.join(p, d, "summary.json")))
        if not sub:
            sys.exit(f"plot_figures: {p}: neither a run folder (summary.json) nor a folder of runs")
        runs += sub
    out = []
    for r in runs:
        with open(os.path.join(r, "summary.json")) as f:
            s = json.load(f)
        resolved = open(os.path.join(r, "scene.resolved.yaml")).read() if os.path.exists(os.path.join(r, "scene.resolved.yaml")) else ""
        s["_dir"] = r
        s["_idealized"] = "kind: idealized" in resolved
        s["_sweep_row"] = sweep_row(r)
        out.append(s)
    return out


def sweep_row(run_dir):
    """The run's row of its sweep's table (sweep.csv in the folder above, column `variant` = the
    run folder's name), or None outside a sweep or for a variant that did not finish ok."""
    parent, name = os.path.split(os.path.normpath(run_dir))
    path = os.path.join(parent, "sweep.csv")
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("variant") == name and row.get("status") == "ok":
                return row
    return None


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def h_over_a(run):
    a = run["derived"].get("bead_diameter_m", 1e-3) if "derived" in run else 1e-3
    return run["parameters"]["h_m"] / a


def eq9(h):
    dz = h - XI_OVER_A - 1.0
    drho = math.sqrt(1.0 - dz * dz) if abs(dz) <= 1 else float("nan")
    return dz, drho


def fig3(runs, out):
    runs = [r for r in runs if os.path.exists(os.path.join(r["_dir"], "velocity_pdf.csv"))]
    if not runs:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(5, 6), sharex=True)
    vmax, pmin, pmax = 0.0, None, 0.0  # the data's extent: |v| of the outermost non-empty bin, PDF range
    for r in runs:
        c = read_csv(os.path.join(r["_dir"], "velocity_pdf.csv"))
        vp = r["analysis"]["velocity_pdf"]
        label = os.path.basename(r["_dir"].rstrip("/"))
        v = c["v_m_per_s"] * 100  # cm/s
        bin_cm = abs(v[1] - v[0]) if len(v) > 1 else 0.0
        for ax, comp in zip(axes, ("vx", "vy")):
            pdf = c[f"pdf_{comp}_s_per_m"] / 100  # per cm/s
            keep = pdf > 0
            if keep.any():
                vmax = max(vmax, np.abs(v[keep]).max() + bin_cm)
                pmin = min(pmin, pdf[keep].min()) if pmin is not None else pdf[keep].min()
                pmax = max(pmax, pdf[keep].max())
            ax.semilogy(v[keep], pdf[keep], "o", ms=3, mfc="none", label=f"{label}")
            fit = vp[comp]
            sig = fit["fit_sigma_m_per_s"]
            status = fit.get("fit_status", "ok")
            if sig and status == "ok":
                pmax = max(pmax, np.nanmax(c[f"gauss_{comp}_s_per_m"]) / 100)
                ax.semilogy(v, c[f"gauss_{comp}_s_per_m"] / 100, "--", lw=1,
                            label=f"Gaussian fit, sigma = {sig * 100:.2f} cm/s, kurtosis {fit['kurtosis']:.1f}")
            else:
                # No curve: the fit failed its check (summary.json's fit_status says why).
                ax.plot([], [], " ", label=textwrap.fill(f"Gaussian fit {status}", 60))
    for ax, comp in zip(axes, ("v_x", "v_y")):
        ax.set_ylabel(f"PDF of ${comp}$ [s/cm]")
        ax.set_ylim(0.5 * pmin if pmin else 1e-4, 3 * pmax if pmax > 0 else None)
        ax.legend(fontsize=7)
    if vmax > 0:
        axes[1].set_xlim(-1.1 * vmax, 1.1 * vmax)
    axes[1].set_xlabel("velocity [cm/s]")
    axes[0].set_title("Fig. 3: horizontal velocity PDFs, N = 1, B = 0")
    fig.tight_layout()
    path = os.path.join(out, "fig3.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def structure_points(runs):
    """(h/a, structure, from the window) per regular run: summary.json's analysis.structure
    (window means), else the final snapshot's values of the sweep's sweep.csv."""
    pts = []
    for r in runs:
        if r["_idealized"]:
            continue
        st = r.get("analysis", {}).get("structure")
        if st:
            pts.append((h_over_a(r), st, True))
            continue
        row = r["_sweep_row"]
        if row and number(row.get("N_c")) is not None:
            pts.append((h_over_a(r), {"dz_over_a": number(row.get("d_z_over_a")),
                                      "dz_spread_over_a": number(row.get("d_z_std_over_a")),
                                      "drho_over_a": number(row.get("d_rho_over_a")),
                                      "drho_spread_over_a": number(row.get("d_rho_std_over_a")),
                                      "N_c": number(row["N_c"]), "N_c_spread": number(row.get("N_c_std"))}, False))
    return sorted(pts, key=lambda t: t[0])


def where_from(pts):
    """The legend's note on where the points come from."""
    window = {p[2] for p in pts}
    return "" if window == {True} else " (final snapshots)" if window == {False} else " (window means and final snapshots)"


def fig6(runs, out):
    pts = structure_points(runs)
    if not pts:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 5))
    hh = np.linspace(1.1, 2.2, 400)
    dz = np.array([eq9(h)[0] for h in hh])
    drho = np.array([eq9(h)[1] for h in hh])
    thr = XI_OVER_A + 1 + math.sqrt(3) / 2
    below = hh <= thr
    ax.plot(hh[below], dz[below], "k-", lw=2.5, label="Eq. 9a $d_z/a$")
    ax.plot(hh[below], drho[below], "k-", lw=1, label="Eq. 9b $d_\\rho/a$")
    ax.axhline(math.sqrt(3) / 2, color="k", ls="--", lw=2.5, xmin=0.0, label="free triangle $\\sqrt{3}/2$")
    ax.axhline(0.5, color="k", ls="--", lw=1, label="free triangle $1/2$")
    ax.axvline(thr, color="0.6", ls=":", lw=1)
    h = [p[0] for p in pts]
    ax.errorbar(h, [p[1]["dz_over_a"] or np.nan for p in pts], yerr=[p[1]["dz_spread_over_a"] or 0 for p in pts],
                fmt="o", color="C0", label="$d_z/a$ (ours)" + where_from(pts))
    ax.errorbar(h, [p[1]["drho_over_a"] or np.nan for p in pts], yerr=[p[1]["drho_spread_over_a"] or 0 for p in pts],
                fmt="s", color="C1", label="$d_\\rho/a$ (ours)" + where_from(pts))
    ax.set_xlabel("$h/a$")
    ax.set_ylabel("$d_z/a$, $d_\\rho/a$")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=3)
    ax.set_title("Fig. 6: first-neighbour distances")
    fig.tight_layout()
    path = os.path.join(out, "fig6.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig7(runs, out):
    pts = structure_points(runs)
    if not pts:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.errorbar([p[0] for p in pts], [p[1]["N_c"] for p in pts], yerr=[p[1]["N_c_spread"] or 0 for p in pts],
                fmt="o", color="C2", label="$N_c$ (ours)" + where_from(pts))
    ax.axhline(1, color="k", lw=1, label="crystal, $N_c = 1$")
    ax.axhline(3, color="k", ls="--", lw=1, label="triangles, $N_c = 3$")
    ax.set_xlabel("$h/a$")
    ax.set_ylabel("$N_c$")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    ax.set_title("Fig. 7: mean chain length")
    fig.tight_layout()
    path = os.path.join(out, "fig7.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig8(runs, out):
    gs = [r for r in runs if os.path.exists(os.path.join(r["_dir"], "g_rho.csv"))]
    if not gs:
        return None
    gs.sort(key=lambda r: (r["_idealized"], -h_over_a(r)))
    fig, ax = plt.subplots(figsize=(6, 1.2 + 1.0 * (len(gs) + 1)))
    shift = 0.0
    cmap = plt.get_cmap("viridis")
    curves = []
    # The grey "top beads" curve: the tallest regular run that has triangles.
    top_run = None
    for r in sorted(gs, key=lambda r: -h_over_a(r)):
        if r["_idealized"] or top_run is not None:
            continue
        c = read_csv(os.path.join(r["_dir"], "g_rho.csv"))
        if (r["analysis"].get("structure") or {}).get("triangles", 0) and np.isfinite(c["g_top"]).any():
            top_run = r
    top_done = False
    for r in reversed(gs):  # bottom curve first
        curves.append(r)
    for i, r in enumerate(curves):
        c = read_csv(os.path.join(r["_dir"], "g_rho.csv"))
        x = c["rho_over_a"]
        color = "teal" if r["_idealized"] else cmap(min(1.0, max(0.0, (h_over_a(r) - 1.2) / 0.8)))
        label = "idealized" if r["_idealized"] else f"h/a = {h_over_a(r):.2f}"
        ax.fill_between(x, shift + c["g"] - c["g_std"], shift + c["g"] + c["g_std"], color=color, alpha=0.3, lw=0)
        ax.plot(x, shift + c["g"], color=color, lw=1)
        ax.axhline(shift, color="0.5", ls="--", lw=0.5)
        ax.text(x[-1], shift + 1.0, label, fontsize=7, ha="right")
        shift += 4.0
        if r is top_run and not top_done:
            ax.plot(x, shift + c["g_top"], color="0.5", lw=1)
            ax.axhline(shift, color="0.5", ls="--", lw=0.5)
            ax.text(x[-1], shift + 1.0, f"top beads, h/a = {h_over_a(r):.2f}", fontsize=7, ha="right")
            shift += 4.0
            top_done = True
    s = math.sqrt(math.sqrt(3) * math.pi / (2 * 0.5))  # Eq. 10 at phi = 0.5
    for m in (1, math.sqrt(3), 2, math.sqrt(7), 3):
        ax.axvline(m * s, color="0.7", lw=0.7)
    ax.set_xlabel("$\\rho/a$")
    ax.set_ylabel("$g(\\rho)$ + 4 k")
    ax.set_title("Fig. 8: g($\\rho$); vertical lines: hexagonal lattice of mesh s (Eq. 10)")
    fig.tight_layout()
    path = os.path.join(out, "fig8.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig10(runs, out):
    ts = [r for r in runs if os.path.exists(os.path.join(r["_dir"], "theta.csv"))]
    if not ts:
        return None
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="polar")
    colors = ("red", "green", "blue")
    for j, r in enumerate(ts):
        c = read_csv(os.path.join(r["_dir"], "theta.csv"))
        mid = np.radians(0.5 * (c["angle_lo_deg"] + c["angle_hi_deg"]))
        n = c["theta_count"].sum()
        if n == 0:
            continue
        w = c["angle_hi_deg"] - c["angle_lo_deg"]
        for d in range(3):
            dens = c[f"theta_domain{d}"] / (n * w)
            keep = dens > 0
            ax.plot(mid[keep], dens[keep], "os^D"[j % 4], color=colors[d], ms=4, mfc="none",
                    label=f"domain {d}" if j == 0 else None)
    ax.set_title("Fig. 10b: distribution of $\\theta$ [1/deg]")
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(-0.1, -0.1))
    fig.tight_layout()
    path = os.path.join(out, "fig10.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def has_figure_data(r):
    """True when the run feeds at least one figure."""
    files = ("velocity_pdf.csv", "g_rho.csv", "theta.csv")
    return (any(os.path.exists(os.path.join(r["_dir"], f)) for f in files)
            or bool(structure_points([r])))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out", required=True, help="folder for the PNG files")
    ap.add_argument("runs", nargs="+", help="run folders or folders of run folders")
    args = ap.parse_args()
    runs = find_runs(args.runs)
    if not any(has_figure_data(r) for r in runs):
        print(f"plot_figures: nothing to plot in {' '.join(args.runs)}: none of its {len(runs)} runs has "
              "velocity_pdf.csv, g_rho.csv, theta.csv or analysis.structure in summary.json, nor a row of a "
              "sweep's sweep.csv; give the scene an analysis: section (README, \"Observables during a run\")",
              file=sys.stderr)
        sys.exit(2)
    os.makedirs(args.out, exist_ok=True)
    for f in (fig3, fig6, fig7, fig8, fig10):
        p = f(runs, args.out)
        if p:
            print(p)


if __name__ == "__main__":
    main()
