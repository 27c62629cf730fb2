#!/usr/bin/python3
"""The paper's reproduction from one command (tools/reproduce.sh runs this file): every run of
the plan below, one thread each and as many at once as --jobs, seed by seed and longest first; then the
pictures (magbeads render), the plots (tools/plot_figures.py) and the report
(tools/make_report.py).

    tools/reproduce.sh [--reduced] [--seeds N] [--stage figures|extras|all] [--jobs J]
                       [--threads T] [--bin PATH] [--out DIR] [--report PATH] [--img DIR]
                       [--only GLOB ...] [--keep] [--dry-run] [--no-report]

The plan.  Figures (`--stage figures`): Figs. 5-8 at h/a = 1.2-2.0 in steps of 0.1 and at
1.92, 1.95, 1.98 (scenes/fig5_8.yaml, N seeds each); Fig. 3's single bead (scenes/fig3.yaml,
max(N, 4) seeds); Fig. 4 at 30, 100 and 300 G (scenes/fig4.yaml, N seeds); the idealized system
of Figs. 9-10 (scenes/fig9_10.yaml, N seeds).  Extras (`--stage extras`), at h/a = 1.8 on
scenes/fig5_8.yaml unless said: the ramp rate (3 and 300 G/s and a 10 ms quench to 300 G, each
then held 10 s at 300 G; the 30 G/s run is the figure run); the paper's printed (e_s, alpha) =
(0.7, 0.044) at h/a = 1.6, 1.8 and 2.0 and on Fig. 3's single bead; the paper's numerics
(run.dt 1e-5 s, magnetic.far_every 1, magnetic.cutoff 10 mm, magnetic.tail none).  Each run is
the scene plus --set arguments, written beside it in OUT/<run>/reproduce.json; nothing of the
model is set here except where a run exists to change it (the printed pair, the paper's
numerics), so every other run takes the model's defaults.  --reduced runs the same plan on
scenes/ci/*.yaml (small cells, ~1 s of simulated time; fewer heights, and the ramp series at
200, 600 (the figure run) and 6000 G/s and a quench, each held 0.5 s).

Resuming.  A run goes to OUT/<run>.partial and is renamed to OUT/<run> only when it finished
(status ok), so OUT/<run> is always a whole run.  On a new call every finished run whose scene
is still the one the plan asks for (checked by magbeads itself: `magbeads run ... --resume`
compares the resolved scenes) is reused, and a run that was stopped resumes from its last
checkpoint (`magbeads run -o OUT/<run>.partial --resume`).  A finished run made with another
scene or another model (a changed default) is never overwritten: the call stops (exit 2) and
names it, so that stale runs cannot enter a report.  --keep is accepted for older command
lines; reuse is the default.  --only GLOB runs a part of the plan (the runs whose names, as
--dry-run prints them, match one of the globs: `--stage extras --only 'extras/printed/*'`), so
that a long plan can be made in pieces; the report is still made from every finished run.

Progress: one line for the whole plan (runs done / total, simulated seconds done / total, the
cost-weighted fraction, elapsed time and the ETA from the rate measured in this call), redrawn
in place on a terminal and printed as plain lines otherwise.  The wall time of the call is
printed at the end and appended to OUT/calls.jsonl; the report puts every wall time under its
last heading, "## Wall time", so that the numbers above it do not depend on the machine.
"""
import argparse
import concurrent.futures
import ctypes
import fnmatch
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"

# The paper's printed calibration (Sec. II B) and numerics (Sec. II), the two variants of the
# extras; every other run takes the model's defaults.
PRINTED_PAIR = ["contact.e_floor=0.7", "contact.floor_tilt_max=0.044"]
PAPER_NUMERICS = ["run.dt=1e-5 s", "magnetic.far_every=1", "magnetic.cutoff=10 mm", "magnetic.tail=none"]

# Cost of a run for the schedule and the ETA, in seconds of one core: steps x (a fixed cost per
# step + a cost per bead and step), measured on the main case and Fig. 3's single bead with the
# default numerics; the direct dipole sum every step (magnetic.far_every 1) costs about 3.9 times
# as much.  Only the order of the runs and the first ETA depend on these numbers; the ETA then
# follows the rate measured in the call.
COST_STEP_S = 0.25e-6
COST_BEAD_STEP_S = 45e-9
COST_DIRECT_SUM = 3.9


def add_start(part, wall, more=None):
    """Adds one start of a run (its wall time [s], and `more` fields) to its reproduce.json, which
    keeps the starts before a resume: wall_s sums them and starts counts them."""
    info_path = os.path.join(part, "reproduce.json")
    info = {}
    if os.path.exists(info_path):
        with open(info_path) as f:
            info = json.load(f)
    info.update(more or {})
    info.update({"wall_s": info.get("wall_s", 0.0) + wall, "starts": info.get("starts", 0) + 1})
    with open(info_path, "w") as f:
        json.dump(info, f, indent=1)


def record_if_missing(r, folder, threads):
    """A finished run of the plan made by hand (`magbeads run` with the plan's command) has no
    reproduce.json, and the report reads only folders with one: write it from the plan, its wall
    time from summary.json, and say how it was made.  Only called once its scene has been checked
    to be the plan's."""
    info_path = os.path.join(folder, "reproduce.json")
    if os.path.exists(info_path):
        return
    with open(os.path.join(folder, "summary.json")) as f:
        perf = json.load(f).get("performance", {})
    info = r.record(perf.get("threads", threads), None)
    info.update({"wall_s": perf.get("wall_time_s", 0.0), "starts": 1,
                 "made": "outside tools/reproduce.sh, with the plan's scene (checked when it was reused); "
                         "wall_s is its summary.json's wall_time_s, of its last start"})
    with open(info_path, "w") as f:
        json.dump(info, f, indent=1)


class Run:
    """One planned run: OUT/<name>, made by `magbeads run scene --set ...`."""

    def __init__(self, name, group, seed, stage, scene, sets, what):
        self.name, self.group, self.seed, self.stage = name, group, seed, stage
        self.scene, self.sets, self.what = scene, sets + [f"run.seed={seed}"], what
        self.n = self.steps = self.duration = self.dt = None
        self.cost = 0.0
        self.state = "todo"  # todo, reused, running, done, failed
        self.proc = None
        self.t0 = None
        self.frac0 = 0.0
        self.frac = 0.0
        self.resumed = False
        self.log = None

    def set_args(self):
        out = []
        for s in self.sets:
            out += ["--set", s]
        return out

    def command(self, binary, threads, outdir, resume=False):
        cmd = [binary, "run", self.scene, "-o", outdir, "--threads", str(threads)] + self.set_args()
        return cmd + (["--resume"] if resume else [])

    def record(self, threads, binary_sha):
        """What reproduce.json says of this run besides its starts: the plan's point and command."""
        return {"name": self.name, "group": self.group, "seed": self.seed, "stage": self.stage, "what": self.what,
                "scene": self.scene, "sets": self.sets, "threads": threads,
                "command": " ".join(shq(x) for x in ["magbeads"] + self.command("magbeads", threads, "OUT/" + self.name)[1:]),
                "magbeads_sha256": binary_sha}


def hname(h):
    return f"h={h:.2f}mm"


def hshort(h):
    """h/a in a file name: 1.8, 2.0, 1.95."""
    return f"{h:.1f}" if abs(h - round(h, 1)) < 1e-9 else f"{h:.2f}"


def plan(reduced, seeds, stage):
    """The runs of the reproduction, figures first, then the extras."""
    sc = "scenes/ci" if reduced else "scenes"
    if reduced:
        heights = [1.2, 1.4, 1.6, 1.8, 1.95, 2.0]
        ramp_to, hold = 300, 0.5
        rates = [("slow", 200), ("fast", 6000), ("quench", 30000)]
    else:
        heights = [round(1.2 + 0.1 * k, 2) for k in range(9)] + [1.92, 1.95, 1.98]
        ramp_to, hold = 300, 10.0
        rates = [("slow", 3), ("fast", 300), ("quench", 30000)]
    heights.sort()
    seed_list = list(range(1, seeds + 1))
    runs = []

    def add(group, st, scene, sets, what, seed_set=seed_list):
        for s in seed_set:
            runs.append(Run(f"{group}/seed={s}", group, s, st, scene, sets, what))

    if stage in ("figures", "all"):
        for h in heights:
            add(f"fig5_8/{hname(h)}", "figures", f"{sc}/fig5_8.yaml", [f"cell.h={h:.2f} mm"], f"Figs. 5-8, h/a = {h:.2f}")
        add("fig3", "figures", f"{sc}/fig3.yaml", [], "Fig. 3", list(range(1, max(seeds, 4) + 1)))
        for b in (30, 100, 300):
            add(f"fig4/B={b}G", "figures", f"{sc}/fig4.yaml", [f"field.b={b} G"], f"Fig. 4, B = {b} G")
        add("fig9_10", "figures", f"{sc}/fig9_10.yaml", [], "Figs. 9-10, the idealized system")
    if stage in ("extras", "all"):
        for label, rate in rates:
            what = "quench (10 ms ramp)" if label == "quench" else f"ramp at {rate} G/s"
            add(f"extras/ramp_{label}", "extras", f"{sc}/fig5_8.yaml",
                ["cell.h=1.80 mm", f"field.ramp={{rate: {rate} G/s, to: {ramp_to} G}}",
                 f"run.duration={ramp_to / rate + hold:g} s"], f"h/a = 1.8, {what}, then {hold:g} s at {ramp_to} G")
        for h in (1.6, 1.8, 2.0):
            add(f"extras/printed/{hname(h)}", "extras", f"{sc}/fig5_8.yaml", [f"cell.h={h:.2f} mm"] + PRINTED_PAIR,
                f"h/a = {h:.1f}, the printed (e_s, alpha)")
        add("extras/printed/fig3", "extras", f"{sc}/fig3.yaml", PRINTED_PAIR, "Fig. 3, the printed (e_s, alpha)",
            list(range(1, max(seeds, 4) + 1)))
        add(f"extras/paper_numerics/{hname(1.8)}", "extras", f"{sc}/fig5_8.yaml", ["cell.h=1.80 mm"] + PAPER_NUMERICS,
            "h/a = 1.8, the paper's numerics")
    return runs


# ----------------------------------------------------------------------------- magbeads calls
def die_with_parent():
    """In the child: SIGTERM when the reproduction dies, even by SIGKILL (Linux prctl)."""
    try:
        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def check(binary, r):
    """Validates the run's scene with `magbeads check` and reads N, dt and the step count."""
    p = subprocess.run([binary, "check", r.scene] + r.set_args(), capture_output=True, text=True)
    if p.returncode != 0:
        return p.stdout + p.stderr
    n = re.search(r"N = (\d+)", p.stdout)
    st = re.search(r"^steps\s+(\d+) for (\S+) s", p.stdout, re.M)
    dt = re.search(r"\(dt = (\S+) s;", p.stdout)
    if not (n and st and dt):
        return "cannot read N, dt and the step count from `magbeads check`:\n" + p.stdout
    r.n, r.steps, r.duration, r.dt = int(n.group(1)), int(st.group(1)), float(st.group(2)), float(dt.group(1))
    direct = any(s.replace(" ", "") == "magnetic.far_every=1" for s in r.sets)
    r.cost = r.steps * (COST_STEP_S + COST_BEAD_STEP_S * r.n * (COST_DIRECT_SUM if direct else 1.0))
    return None


def same_scene(binary, r, folder):
    """None when folder's run is the one r asks for (magbeads' own comparison of the resolved
    scenes, through a --resume that finds nothing to resume and writes nothing), else why not."""
    p = subprocess.run(r.command(binary, 1, folder, resume=True), capture_output=True, text=True)
    text = p.stdout + p.stderr
    if "the scene differs" in text:
        return text.split("was run with (scene.resolved.yaml):", 1)[-1].split("; resume with")[0].strip()
    if "no checkpoint in" in text:
        return None
    return "magbeads could not compare the scenes: " + text.strip()


def status_ok(folder):
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            return json.load(f).get("status") == "ok"
    except (OSError, ValueError):
        return False


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ----------------------------------------------------------------------------- progress
def hms(s):
    s = int(round(max(s, 0)))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class Progress:
    """The one line of the whole plan: on a terminal redrawn in place, else a plain line at
    each finished run and every `every` seconds."""

    def __init__(self, runs, every=60.0):
        self.runs, self.tty, self.every = runs, sys.stderr.isatty(), every
        self.start = time.time()
        self.last = 0.0
        self.todo_cost = sum(r.cost for r in runs if r.state == "todo")

    def line(self):
        n = len(self.runs)
        done = sum(r.state in ("done", "reused") for r in self.runs)
        running = sum(r.state == "running" for r in self.runs)
        sim_total = sum(r.duration for r in self.runs)
        sim_done = sum(r.duration * (1.0 if r.state in ("done", "reused") else r.frac) for r in self.runs)
        cost_total = sum(r.cost for r in self.runs)
        cost_done = sum(r.cost * (1.0 if r.state in ("done", "reused") else r.frac) for r in self.runs)
        # The rate of this call: the cost done since it started (not the runs reused, nor the
        # part of a resumed run done before).
        made = sum(r.cost * ((1.0 if r.state == "done" else r.frac) - r.frac0)
                   for r in self.runs if r.state in ("done", "running"))
        el = time.time() - self.start
        left = cost_total - cost_done
        eta = hms(left / (made / el)) if made > 0 and el > 0 else "?"
        failed = sum(r.state == "failed" for r in self.runs)
        return (f"reproduce: {done}/{n} runs ({running} running{f', {failed} failed' if failed else ''}), "
                f"{sim_done:.0f}/{sim_total:.0f} simulated s, {100 * cost_done / max(cost_total, 1e-30):.1f}% of the cost, "
                f"elapsed {hms(el)}, ETA {eta}")

    def show(self, force=False):
        now = time.time()
        if self.tty:
            sys.stderr.write("\r\033[K" + self.line())
            sys.stderr.flush()
        elif force or now - self.last >= self.every:
            print(self.line(), file=sys.stderr, flush=True)
            self.last = now

    def say(self, msg):
        """A message above the progress line."""
        if self.tty:
            sys.stderr.write("\r\033[K" + msg + "\n")
            self.show()
        else:
            print(msg, file=sys.stderr, flush=True)

    def end(self):
        if self.tty:
            sys.stderr.write("\n")


def log_fraction(path, r):
    """The fraction of a run done, from the last progress line of its log (t = T / T_END s)."""
    try:
        with open(path, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 2048))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    m = re.findall(r"t = ([0-9.]+) / ([0-9.]+) s", tail)
    if not m:
        return None
    t, t_end = float(m[-1][0]), float(m[-1][1])
    return min(1.0, t / t_end) if t_end > 0 else None


# ----------------------------------------------------------------------------- the runs
class Scheduler:
    def __init__(self, a, runs):
        self.a, self.runs = a, runs
        self.stop = False
        self.logs = os.path.join(a.out, "logs")

    def partial(self, r):
        return os.path.join(self.a.out, r.name + ".partial")

    def final(self, r):
        return os.path.join(self.a.out, r.name)

    def start(self, r, prog):
        part = self.partial(r)
        resume = os.path.exists(os.path.join(part, "checkpoint.bin"))
        if os.path.exists(part) and not resume:
            shutil.rmtree(part)  # stopped before its first checkpoint: nothing to keep
        os.makedirs(os.path.dirname(part), exist_ok=True)
        os.makedirs(self.logs, exist_ok=True)
        r.log = os.path.join(self.logs, r.name.replace("/", "__") + ".log")
        r.resumed = resume
        r.frac = r.frac0 = 0.0
        r.t0 = time.time()
        r.proc = subprocess.Popen(r.command(self.a.bin, self.a.threads, part, resume=resume),
                                  stdout=open(r.log, "w"), stderr=subprocess.STDOUT, preexec_fn=die_with_parent)
        r.state = "running"
        r.first_frac = None

    def finish(self, r, prog):
        rc = r.proc.returncode
        wall = time.time() - r.t0
        part = self.partial(r)
        if rc == 0 and status_ok(part):
            add_start(part, wall, r.record(self.a.threads, self.a.bin_sha))
            os.rename(part, self.final(r))
            r.state = "done"
            prog.say(f"reproduce: {r.name} done ({wall:.0f} s{', resumed' if r.resumed else ''})")
            return
        if r.resumed and rc == 2 and "--resume:" in open(r.log, errors="replace").read():
            # The checkpoint is of another scene or unreadable: a partial run is not a result,
            # so start this one afresh.
            prog.say(f"reproduce: {r.name}: cannot resume ({last_line(r.log)}); starting it afresh")
            shutil.rmtree(part)
            r.state = "todo"
            return
        if os.path.isdir(part):
            # The wall time of this start, so that a resumed run reports the whole of it.
            add_start(part, wall)
        if self.stop:
            # Stopped by a signal: keep the partial run (and its checkpoint) to resume.
            r.state = "todo"
            return
        r.state = "failed"
        prog.say(f"reproduce: {r.name} failed (exit {rc}), see {r.log}:\n  " + "\n  ".join(tail(r.log, 3)))

    def loop(self):
        a = self.a
        # Seed by seed (every point's first seed, then every point's second, ...), longest first
        # within a seed, so that a reproduction stopped half way has every point at fewer seeds
        # rather than some points at all seeds and others at none.
        todo = sorted((r for r in self.runs if r.state == "todo"), key=lambda r: (r.seed, -r.cost))
        prog = Progress(self.runs, every=a.progress_every)
        prog.show(force=True)
        queue = list(todo)
        while (queue and not self.stop) or any(r.state == "running" for r in self.runs):
            while queue and not self.stop and sum(r.state == "running" for r in self.runs) < a.jobs:
                self.start(queue.pop(0), prog)
            time.sleep(0.5)
            changed = False
            for r in self.runs:
                if r.state != "running":
                    continue
                fr = log_fraction(r.log, r)
                if fr is not None:
                    if r.first_frac is None:  # a resumed run's first line says where it started
                        r.first_frac = fr
                        r.frac0 = fr if r.resumed else 0.0
                    r.frac = max(r.frac, fr)
                if r.proc.poll() is not None:
                    self.finish(r, prog)
                    if r.state == "todo" and not self.stop:
                        queue.insert(0, r)
                    changed = True
            while queue and not self.stop and sum(r.state == "running" for r in self.runs) < a.jobs:
                self.start(queue.pop(0), prog)
            prog.show(force=changed)
        prog.end()
        return prog


def last_line(path):
    t = tail(path, 1)
    return t[0] if t else ""


def tail(path, n):
    try:
        with open(path, errors="replace") as f:
            return [x.rstrip() for x in f.readlines()[-n:]]
    except OSError:
        return []


def shq(s):
    return s if re.fullmatch(r"[A-Za-z0-9_./=:+-]+", s) else "'" + s.replace("'", "'\\''") + "'"


# ----------------------------------------------------------------------------- after the runs
def render_all(a, runs):
    """The pictures: Fig. 1(b), Fig. 4, Fig. 5 (every height and the printed pair's 1.8 mm, on
    one colour scale) and Fig. 9, each from seed 1, in the paper's windows for the full runs."""
    done = {r.name: os.path.join(a.out, r.name) for r in runs if r.state in ("done", "reused")}
    os.makedirs(a.img, exist_ok=True)
    heights = sorted({float(re.search(r"h=([0-9.]+)mm", r.group).group(1)) for r in runs if r.group.startswith("fig5_8/")})
    full = not a.reduced
    c30 = ["--crop", "[15 mm, 15 mm, 45 mm, 45 mm]"] if full else []
    jobs = []

    def snap(name):
        d = done.get(name)
        return os.path.join(d, "snapshots", "final.xyz") if d else None

    def render(png, xyz, *opts):  # 800 x 800 unless opts give the size (render takes each option once)
        if xyz and os.path.exists(xyz):
            size = [] if "--width" in opts else ["--width", "800", "--height", "800"]
            jobs.append([a.bin, "render", xyz] + size + list(opts) + ["-o", os.path.join(a.img, png)])

    # Fig. 5's colour scale: bead-centre heights from resting on the floor (a/2) to touching the
    # lid of the tallest cell (h_max - a/2), the same for every panel.  The view is a scene file
    # written into OUT (render --scene takes the scene's first view).
    view = os.path.join(a.out, "fig5_view.yaml")
    if heights:
        hi = max(heights) - 0.5
        with open(view, "w") as f:
            f.write("# The view of tools/reproduce.py's Fig. 5 panels: coloured by height on one fixed range,\n"
                    f"# a/2 to h_max - a/2 with h_max = {max(heights):.2f} mm, with a colour bar.\n"
                    "output: {views: [{name: fig5, view: top, color_by: height, "
                    f"color_range: [0.5 mm, {hi:.2f} mm], colorbar: true, png: true, mp4: false}}]}}\n")
    f18 = snap(f"fig5_8/{hname(1.8)}/seed=1")
    render("fig1_top.png", f18, "--view", "top", "--color", "height", *c30)
    side = ["--slab", "[28 mm, 32 mm]", "--width", "1600", "--height", "240"] if full else []
    render("fig1_side.png", f18, "--view", "side", "--color", "height", *c30, *side)
    for b in (30, 100, 300):
        crop = ["--crop", "[27.5 mm, 27.5 mm, 62.5 mm, 62.5 mm]"] if full else []
        render(f"fig4_B{b}G.png", snap(f"fig4/B={b}G/seed=1"), "--view", "top", "--color", "fixed", *crop)
    for h in heights:
        render(f"fig5_h{hshort(h)}.png", snap(f"fig5_8/{hname(h)}/seed=1"), "--scene", view, *c30)
    render("fig5_printed_h1.8.png", snap(f"extras/printed/{hname(1.8)}/seed=1"), "--scene", view, *c30)
    ideal = done.get("fig9_10/seed=1")
    if ideal:
        ann = os.path.join(ideal, "annotated.xyz")
        with open(os.path.join(ideal, "analyze.json"), "w") as f:
            subprocess.run([a.bin, "analyze", os.path.join(ideal, "snapshots", "final.xyz"), "-o", ann], stdout=f, check=True)
        crop = ["--crop", "[3.8 mm, 3.65 mm, 28.8 mm, 28.65 mm]"] if full else []
        render("fig9_domains.png", ann, "--view", "top", "--color", "domain", *crop)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        res = list(ex.map(lambda c: subprocess.run(c, capture_output=True, text=True), jobs))
    bad = [(c, p) for c, p in zip(jobs, res) if p.returncode != 0]
    for c, p in bad:
        print(f"reproduce: render failed: {' '.join(c)}\n{p.stderr}", file=sys.stderr)
    return not bad


def main():
    ap = argparse.ArgumentParser(prog="tools/reproduce.sh", description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 2)[2], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reduced", action="store_true", help="the small scenes of scenes/ci (seconds, not hours)")
    ap.add_argument("--seeds", type=int, default=3, help="seeds per point (default 3; Fig. 3 takes at least 4)")
    ap.add_argument("--stage", choices=("figures", "extras", "all"), default="all",
                    help="the figure set, the extras, or both (default all)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at once (default: the cores, %(default)s)")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/release/magbeads"), help="the magbeads binary")
    ap.add_argument("--out", help="run folder (default runs/reproduction, or runs/reproduction-reduced)")
    ap.add_argument("--report", help="the report (default docs/reproduction.md, or docs/reproduction-reduced.md)")
    ap.add_argument("--img", help="its image folder (default docs/img/reproduction, or docs/img/reproduction-reduced)")
    ap.add_argument("--keep", action="store_true", help="reuse the finished runs (the default; kept for older command lines)")
    ap.add_argument("--only", action="append", metavar="GLOB",
                    help="run only the plan's runs whose name matches GLOB (fnmatch, e.g. 'extras/printed/*'; "
                         "repeatable); the report still reads every finished run of the plan")
    ap.add_argument("--dry-run", action="store_true", help="print the plan (each run's command) and stop")
    ap.add_argument("--no-report", action="store_true", help="make the runs only: no pictures, plots or report")
    ap.add_argument("--progress-every", type=float, default=60.0, help=argparse.SUPPRESS)
    a = ap.parse_args()
    for k in ("seeds", "jobs", "threads"):
        if getattr(a, k) < 1:
            ap.error(f"--{k} wants a positive integer")
    red = "-reduced" if a.reduced else ""
    a.out = os.path.abspath(a.out or os.path.join(ROOT, f"runs/reproduction{red}"))
    a.report = os.path.abspath(a.report or os.path.join(ROOT, f"docs/reproduction{red}.md"))
    a.img = os.path.abspath(a.img or os.path.join(ROOT, f"docs/img/reproduction{red}"))
    a.bin = os.path.abspath(a.bin)
    if not (os.path.isfile(a.bin) and os.access(a.bin, os.X_OK)):
        print(f"reproduce: no magbeads binary at {a.bin} (build first, or --bin)", file=sys.stderr)
        return 2
    os.chdir(ROOT)  # the scenes' paths are the repository's
    t_call = time.time()
    runs = plan(a.reduced, a.seeds, a.stage)
    if a.only and not any(fnmatch.fnmatchcase(r.name, g) for r in runs for g in a.only):
        print(f"reproduce: no run of the plan matches --only {' '.join(a.only)} (names as --dry-run prints them)",
              file=sys.stderr)
        return 2

    # Validate every run's scene and read its size before anything runs: once per point, the
    # seed changing neither.
    first = {}
    for r in runs:
        first.setdefault(r.group, r)
    with concurrent.futures.ThreadPoolExecutor(max(a.jobs, 2)) as ex:
        errs = dict(zip(first, ex.map(lambda r: check(a.bin, r), first.values())))
    for r in runs:
        f = first[r.group]
        r.n, r.steps, r.duration, r.dt, r.cost = f.n, f.steps, f.duration, f.dt, f.cost
    bad = [(r, errs[g]) for g, r in first.items() if errs[g]]
    if bad:
        for r, e in bad:
            print(f"reproduce: {r.name}: {r.scene} {' '.join(r.sets)}:\n{e}", file=sys.stderr)
        return 2
    chosen = [r for r in runs if not a.only or any(fnmatch.fnmatchcase(r.name, g) for g in a.only)]
    if a.dry_run:
        runs = chosen
        for r in sorted(runs, key=lambda r: -r.cost):
            print(f"{r.name}\t{r.cost / 60:.1f} core-min\t" +
                  " ".join(shq(x) for x in r.command("magbeads", a.threads, os.path.join(a.out, r.name))))
        print(f"reproduce: {len(runs)} runs, about {sum(r.cost for r in runs) / 3600:.2f} core-hours "
              f"(about {sum(r.cost for r in runs) / 3600 / min(a.jobs, len(runs)):.2f} h on {a.jobs} cores)")
        return 0

    # Reuse what is finished and still the plan's; never overwrite a finished run.
    finished = [r for r in runs if status_ok(os.path.join(a.out, r.name))]
    with concurrent.futures.ThreadPoolExecutor(max(a.jobs, 2)) as ex:
        diffs = list(ex.map(lambda r: same_scene(a.bin, r, os.path.join(a.out, r.name)), finished))
    stale = [(r, d) for r, d in zip(finished, diffs) if d]
    if stale:
        for r, d in stale:
            print(f"reproduce: {os.path.join(a.out, r.name)} was made with another scene: {d}", file=sys.stderr)
        print(f"reproduce: {len(stale)} finished run(s) in {a.out} differ from the plan (another scene, a changed "
              "default or another binary); nothing was run. Use another --out, or remove those runs.", file=sys.stderr)
        return 2
    for r in finished:
        r.state = "reused"
        record_if_missing(r, os.path.join(a.out, r.name), a.threads)
    occupied = [r for r in chosen if r.state == "todo" and os.path.exists(os.path.join(a.out, r.name))]
    if occupied:
        for r in occupied:
            print(f"reproduce: {os.path.join(a.out, r.name)} exists but holds no finished run; remove it", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    a.bin_sha = sha256(a.bin)
    if finished:
        print(f"reproduce: reusing {len(finished)} finished run(s) of {a.out}", file=sys.stderr)

    sch = Scheduler(a, chosen)  # --only: the other runs are neither run nor counted, but reused in the report

    def on_signal(sig, _frame):
        sch.stop = True
        for r in chosen:
            if r.state == "running" and r.proc.poll() is None:
                r.proc.send_signal(signal.SIGTERM)  # magbeads stops after a step, keeps its checkpoint

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    sch.loop()
    wall = time.time() - t_call
    ran = [r for r in runs if r.state == "done"]
    failed = [r for r in runs if r.state == "failed"]
    with open(os.path.join(a.out, "calls.jsonl"), "a") as f:
        f.write(json.dumps({"started": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(t_call)), "wall_s": wall,
                            "argv": sys.argv[1:], "stage": a.stage, "seeds": a.seeds, "jobs": a.jobs,
                            "threads": a.threads, "cores": os.cpu_count(), "runs_made": len(ran),
                            "runs_reused": len(finished), "failed": [r.name for r in failed],
                            "stopped": sch.stop, "core_s_estimate": sum(r.cost for r in ran)}) + "\n")
    if sch.stop:
        print(f"reproduce: stopped after {hms(wall)}; run the same command again to go on", file=sys.stderr)
        return 4
    if failed:
        print(f"reproduce: {len(failed)} run(s) failed: {' '.join(r.name for r in failed)}; no report written "
              f"(wall time {hms(wall)})", file=sys.stderr)
        return 1
    print(f"reproduce: {len(ran)} run(s) made, {len(finished)} reused; runs in {a.out}; wall time of the runs {hms(wall)}",
          file=sys.stderr)
    if a.no_report:
        return 0
    ok = render_all(a, runs)
    subprocess.run([PY, os.path.join(ROOT, "tools/plot_figures.py"), "-o", a.img,
                    *[os.path.join(a.out, d) for d in ("fig3", "fig5_8", "fig9_10", "extras") if os.path.isdir(os.path.join(a.out, d))]],
                   check=True, stdout=subprocess.DEVNULL)
    canonical = "tools/reproduce.sh" + (" --reduced" if a.reduced else "") + f" --seeds {a.seeds}"
    args = [PY, os.path.join(ROOT, "tools/make_report.py"), "--runs", a.out, "--img", a.img, "-o", a.report,
            "--command", canonical]
    if a.reduced:
        args.append("--reduced")
    if os.environ.get("REPRODUCE_NOTE"):  # a sentence for the report on how the runs were made
        args += ["--note", os.environ["REPRODUCE_NOTE"]]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    wall = time.time() - t_call
    print(f"reproduce: {a.report} written; figures in {a.img}; total wall time {hms(wall)} ({wall:.0f} s)", file=sys.stderr)
    with open(os.path.join(a.out, "calls.jsonl"), "a") as f:
        f.write(json.dumps({"report": a.report, "total_wall_s": wall}) + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
