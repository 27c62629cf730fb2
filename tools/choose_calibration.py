#!/usr/bin/env python3
"""Applies the rule of docs/fidelity.md, section 6, that chooses the model's default calibration.

    tools/choose_calibration.py [--study runs/study] [--markdown]

Reads, for each candidate Ck = (e_s, alpha) below, the sweeps that the rule names (folders of
`magbeads sweep` under --study):
  cand_fig3_*/            the single bead of Fig. 3 (scenes/study/candidates_fig3.yaml), 4 seeds
  cand_Ck/                the 30 mm patch at h = 1.6, 1.7, 1.8, 2.0 mm (scenes/study/candidates.yaml)
  edge_Ck_e/, edge_Ck_a/  the patch at 1.8 mm with e_s -+ 0.01 and alpha -+ 15 %
  ramp3_Ck/, ramp300_Ck/  the patch at 1.8 mm ramped at 3 and 300 G/s
and prints each step's table: eligibility (step 1), the ranking (step 2), the edge and
ramp-rate checks in rank order (step 3), and the chosen point.  Every number is a mean over
seeds with its standard error between seeds (tools/study_table.py).  A candidate or a check
whose runs are missing is reported as such, never passed.
The commands that make the folders are in the headers of scenes/study/candidates*.yaml.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_table  # noqa: E402

CANDIDATES = [("C1", 0.86, 0.036), ("C2", 0.87, 0.047), ("C3", 0.875, 0.064), ("C4", 0.88, 0.061)]
PRINTED_SIGMA = None  # read from the (0.7, 0.044) point of the Fig. 3 sweeps


def rows(d):
    """[(values by key, summary)] of the ok variants of sweep folder d (None if absent)."""
    p = os.path.join(d, "sweep.json")
    if not os.path.exists(p):
        return None
    with open(p) as f:
        sw = json.load(f)
    out = []
    for r in sw["rows"]:
        s_path = os.path.join(d, r["variant"], "summary.json")
        if r.get("status") != "ok" or not os.path.exists(s_path):
            continue
        with open(s_path) as f:
            out.append((dict(zip(sw["keys"], r["si"])), json.load(f)))
    return out


def q(name):
    return dict(study_table.QUANTITIES)[name]


def ms(summaries, name):
    m, se, n = study_table.mean_se([q(name)(s) for s in summaries])
    return (m, se or 0.0, n)


def txt(v, nd=3):
    m, se, n = v
    return "missing" if m is None else f"{m:.{nd}f} ± {se:.{nd}f}"


def fig3(study, e, a):
    """sigma (mean of v_x, v_y fits) [cm/s] and kurtosis (mean of x, y) over the seeds at (e, a)."""
    sig, kur = [], []
    for d in sorted(os.listdir(study)):
        if not d.startswith("cand_fig3_"):
            continue
        for vals, s in rows(os.path.join(study, d)) or []:
            if abs(vals.get("contact.e_floor", -1) - e) > 1e-9 or abs(vals.get("contact.floor_tilt_max", -1) - a) > 1e-9:
                continue
            sx, sy, kx, ky = (q(n)(s) for n in ("sigma_x", "sigma_y", "kurt_x", "kurt_y"))
            if None not in (sx, sy):
                sig.append(0.5 * (sx + sy))
            if None not in (kx, ky):
                kur.append(0.5 * (kx + ky))
    a1, b1, n1 = study_table.mean_se(sig)
    a2, b2, n2 = study_table.mean_se(kur)
    return (a1, b1 or 0.0, n1), (a2, b2 or 0.0, n2)


def by_height(rs, h_mm):
    return [s for vals, s in rs if abs(vals.get("cell.h", 0) - h_mm * 1e-3) < 1e-9]


def claims_18(summ):
    """Step 1's claims at h/a = 1.8 on a list of summaries: (all met, text)."""
    if not summ:
        return False, "missing"
    p2, ratio, lid = ms(summ, "p2-2drho"), ms(summ, "ratio"), ms(summ, "lid")
    if None in (p2[0], ratio[0], lid[0]):
        return False, "missing"
    ok = abs(p2[0]) < 0.1 and 3 <= ratio[0] <= 5 and lid[0] >= 1 / 3
    return ok, f"p2-2drho {txt(p2)} a, ratio {txt(ratio, 2)}, lid {txt(lid)}"


def phase_18(summ):
    """The type of phase at h/a = 1.8: chains (second peak within 0.1 a of 2 d_rho and lid
    fraction >= 1/3) or not; None without runs."""
    if not summ:
        return None
    p2, lid = ms(summ, "p2-2drho"), ms(summ, "lid")
    if None in (p2[0], lid[0]):
        return None
    return abs(p2[0]) < 0.1 and lid[0] >= 1 / 3


def main(argv):
    study = "runs/study"
    if "--study" in argv:
        study = argv[argv.index("--study") + 1]
    sig0, kur0 = fig3(study, 0.7, 0.044)
    if sig0[0] is None:
        print("choose_calibration: no Fig. 3 runs at the printed point (0.7, 0.044)", file=sys.stderr)
        return 2
    print(f"Fig. 3 at the printed point (0.7, 0.044): sigma {txt(sig0, 2)} cm/s, kurtosis {txt(kur0, 2)}\n")
    info = {}
    print("Step 1, eligibility (patch; Fig. 3 width within 10 % of the printed point's):\n")
    print("| candidate | (e_s, alpha) | h/a = 1.8 | h/a = 2.0: upright, N_c | Fig. 3 sigma [cm/s], kurtosis | eligible |")
    print("|---|---|---|---|---|---|")
    for name, e, a in CANDIDATES:
        rs = rows(os.path.join(study, f"cand_{name}"))
        sig, kur = fig3(study, e, a)
        if rs is None or sig[0] is None:
            print(f"| {name} | ({e}, {a}) | missing | missing | missing | no (runs missing) |")
            continue
        ok18, t18 = claims_18(by_height(rs, 1.8))
        s20 = by_height(rs, 2.0)
        up, nc = ms(s20, "upright"), ms(s20, "N_c")
        ok20 = up[0] is not None and nc[0] is not None and up[0] >= 2 / 3 and 2.7 <= nc[0] <= 3.3
        ok3 = abs(sig[0] - sig0[0]) <= 0.1 * sig0[0]
        nmax = max((ms(by_height(rs, h), "N_c") for h in (1.6, 1.7, 1.8)), key=lambda v: v[0] if v[0] is not None else -1)
        info[name] = dict(e=e, a=a, eligible=ok18 and ok20 and ok3, nmax=nmax, upright=up, kurt=kur)
        print(f"| {name} | ({e}, {a}) | {t18}: {'met' if ok18 else 'not met'} | {txt(up)}, {txt(nc, 2)}: "
              f"{'met' if ok20 else 'not met'} | {txt(sig, 2)}, {txt(kur, 2)}: {'met' if ok3 else 'not met'} | "
              f"{'yes' if info[name]['eligible'] else 'no'} |")
    elig = [n for n in info if info[n]["eligible"]]

    def key_tuple(n):
        return (abs(info[n]["nmax"][0] - 5), -info[n]["upright"][0], abs(info[n]["kurt"][0] - 3))

    def tie(x, y, field, f):
        (m1, s1, _), (m2, s2, _) = info[x][field], info[y][field]
        return abs(f(m1) - f(m2)) < 2 * math.hypot(s1, s2)

    fields = [("nmax", lambda m: abs(m - 5)), ("upright", lambda m: -m), ("kurt", lambda m: abs(m - 3))]

    def before(x, y):
        """x ranks before y: the first criterion where they do not tie decides."""
        for field, f in fields:
            if tie(x, y, field, f):
                continue
            return f(info[x][field][0]) < f(info[y][field][0])
        return key_tuple(x) < key_tuple(y)

    order = []
    for n in elig:
        i = 0
        while i < len(order) and before(order[i], n):
            i += 1
        order.insert(i, n)
    print("\nStep 2, ranking of the eligible (ties within two combined standard errors pass to the next criterion):\n")
    print("| rank | candidate | N_c maximum over h/a = 1.6-1.8 (distance from 5) | upright at 2.0 | Fig. 3 kurtosis (distance from 3) |")
    print("|---|---|---|---|---|")
    for i, n in enumerate(order, 1):
        d = info[n]
        print(f"| {i} | {n} | {txt(d['nmax'], 2)} ({abs(d['nmax'][0] - 5):.2f}) | {txt(d['upright'])} | "
              f"{txt(d['kurt'], 2)} ({abs(d['kurt'][0] - 3):.2f}) |")
    print("\nStep 3, not on an edge (h/a = 1.8 claims of step 1 on each neighbour and ramp rate):\n")
    print("| candidate | check | h/a = 1.8 | met |")
    print("|---|---|---|---|")
    results = {}
    for n in order:
        d = info[n]
        e, a = d["e"], d["a"]
        checks = []
        re_, ra_ = rows(os.path.join(study, f"edge_{n}_e")), rows(os.path.join(study, f"edge_{n}_a"))
        for label, rs, key, v in (("e_s - 0.01", re_, "contact.e_floor", e - 0.01), ("e_s + 0.01", re_, "contact.e_floor", e + 0.01),
                                  ("alpha - 15 %", ra_, "contact.floor_tilt_max", a * 0.85), ("alpha + 15 %", ra_, "contact.floor_tilt_max", a * 1.15)):
            summ = [s for vals, s in rs or [] if abs(vals.get(key, -1) - v) < 2e-3 * max(v, 1e-3) + 6e-4]
            checks.append((label, summ, claims_18(summ), None))
        for label, dname in (("3 G/s ramp", f"ramp3_{n}"), ("300 G/s ramp", f"ramp300_{n}")):
            summ = [s for _, s in rows(os.path.join(study, dname)) or []]
            checks.append((label, summ, claims_18(summ), phase_18(summ)))
        results[n] = checks
        for label, summ, (ok, t), phase in checks:
            extra = "" if phase is None else f"; type of phase: {'chains' if phase else 'not chains'}"
            print(f"| {n} | {label} ({len(summ)} seeds) | {t} | {'yes' if ok else 'no'}{extra} |")
    written = [n for n in order if all(ok for _, _, (ok, _), _ in results[n])]
    print("\nAs written (every claim of step 1 at 1.8 on every check):",
          f"{written[0]} is chosen." if written else "no candidate passes.")
    typed = [n for n in order if all((ph if ph is not None else ok) for _, _, (ok, _), ph in results[n])]
    print("With the ramp-rate checks read on the type of phase only (second peak within 0.1 a of 2 d_rho "
          "and lid fraction >= 1/3; the ratio reported):", ", ".join(typed) if typed else "none", "pass, in rank order.")
    for n in order:
        passed = sum(1 for _, _, (ok, _), _ in results[n] if ok)
        print(f"  {n}: {passed} of {len(results[n])} checks met as written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
