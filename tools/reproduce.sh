#!/bin/bash
# Reproduces the paper: every run of the plan (Figs. 3-10 at several seeds, and the extras:
# the ramp rate, the printed (e_s, alpha), the paper's numerics), scheduled one thread each on
# the cores, longest first, resumable after a kill; then the pictures, the plots
# (tools/plot_figures.py) and the report (tools/make_report.py).  The plan, the options and
# how a stopped reproduction goes on are in tools/reproduce.py (`tools/reproduce.sh --help`).
#
#   tools/reproduce.sh [--reduced] [--seeds N] [--stage figures|extras|all] [--jobs J]
#                      [--threads T] [--bin PATH] [--out DIR] [--report PATH] [--img DIR]
#                      [--only GLOB ...] [--keep] [--dry-run] [--no-report]
#
# Defaults: 3 seeds, all stages, as many runs at once as cores, build/release/magbeads,
# runs/reproduction, docs/reproduction.md, docs/img/reproduction (with --reduced: scenes/ci,
# runs/reproduction-reduced, docs/reproduction-reduced.md, docs/img/reproduction-reduced).
# Relative paths are taken from the current folder.
exec /usr/bin/python3 "$(dirname "$0")/reproduce.py" "$@"
