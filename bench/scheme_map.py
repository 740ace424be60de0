#!/usr/bin/python3
"""Charts the scheme map (build/bench/scheme_map): where each gas scheme stops being stable, and
its accuracy against its cost.

usage: scheme_map.py BUILD_DIR [--out DIR] [--csv FILE]

Runs BUILD_DIR/bench/scheme_map (or reads --csv FILE) and writes into DIR (default docs/schemes):
  scheme_map.csv            the runs, one row each (see bench/scheme_map.cpp)
  scheme_map_stability.png  scheme x CFL, per problem: stable, oscillating or failed
  scheme_map_cost.png       L1 density error against cell-stage updates, stable runs only
  scheme_map_limits.md      the largest stable CFL of every scheme on every problem

A run is *failed* if it stopped (unphysical state or a collapsing time step), *oscillating* if
it finished with an L1 density error above OSCILLATION_L1 x that of the same scheme at CFL 0.1
or (1-D problems) a total variation more than OSCILLATION_TV above the exact solution's, and
*stable* otherwise. A scheme's largest stable CFL is the largest of the map's CFL numbers up to
which every run is stable.
"""
import argparse
import csv
import shutil
import tempfile
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("scheme_map.py: needs matplotlib (apt install python3-matplotlib; scripts/setup.sh does)")
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
OSCILLATION_L1 = 1.5
OSCILLATION_TV = 0.25
PROBLEMS = ["sod", "moving_shock", "isentropic_vortex"]
STATUS_COLOUR = {"stable": "#4caf50", "oscillating": "#ffb300", "failed": "#d32f2f"}


def scheme_name(row):
    return f"{row['flux']} + {row['reconstruction']} + {row['integrator']}"


def classify(rows):
    """Adds 'status' to every row."""
    smallest = min(float(r["cfl"]) for r in rows)
    reference = {(r["problem"], scheme_name(r)): float(r["l1_rho"]) for r in rows
                 if float(r["cfl"]) == smallest and r["completed"] == "1"}
    for r in rows:
        if r["completed"] != "1":
            r["status"] = "failed"
            continue
        l1_ref = reference.get((r["problem"], scheme_name(r)), np.inf)
        tv = float(r["tv_excess"])
        oscillating = float(r["l1_rho"]) > OSCILLATION_L1 * l1_ref or (np.isfinite(tv) and tv > OSCILLATION_TV)
        r["status"] = "oscillating" if oscillating else "stable"


def largest_stable_cfl(rows):
    """{(problem, scheme): largest CFL up to which every run is stable (0 if none)}."""
    by_scheme = defaultdict(list)
    for r in rows:
        by_scheme[(r["problem"], scheme_name(r))].append((float(r["cfl"]), r["status"]))
    limits = {}
    for key, runs in by_scheme.items():
        limit = 0.0
        for cfl, status in sorted(runs):
            if status != "stable":
                break
            limit = cfl
        limits[key] = limit
    return limits


def write_stability_figure(rows, problems, schemes, cfls, path):
    fig, axes = plt.subplots(1, len(problems), figsize=(17, 7), sharey=True, squeeze=False)
    axes = axes[0]
    code = {"stable": 0, "oscillating": 1, "failed": 2}
    cmap = matplotlib.colors.ListedColormap([STATUS_COLOUR[s] for s in code])
    for ax, problem in zip(axes, problems):
        grid = np.full((len(schemes), len(cfls)), np.nan)
        for r in rows:
            if r["problem"] == problem:
                grid[schemes.index(scheme_name(r)), cfls.index(float(r["cfl"]))] = code[r["status"]]
        ax.imshow(grid, cmap=cmap, vmin=0, vmax=2, aspect="auto")
        ax.set_xticks(range(len(cfls)), [f"{c:g}" for c in cfls], fontsize=7)
        ax.set_yticks(range(len(schemes)), schemes, fontsize=7)
        if 1.0 in cfls:
            ax.axvline(cfls.index(1.0) + 0.5, color="k", lw=1)
        ax.set(title=problem, xlabel="CFL")
    handles = [matplotlib.patches.Patch(color=c, label=s) for s, c in STATUS_COLOUR.items()]
    fig.legend(handles=handles, loc="lower center", ncol=3)
    fig.suptitle("where each scheme stops being stable (the case file allows CFL <= 1: black line)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    fig.savefig(path, dpi=100)


def write_cost_figure(rows, problems, schemes, path):
    fig, axes = plt.subplots(1, len(problems), figsize=(17, 5.5), squeeze=False)
    axes = axes[0]
    colours = plt.cm.tab20(np.linspace(0, 1, len(schemes)))
    for ax, problem in zip(axes, problems):
        for colour, scheme in zip(colours, schemes):
            runs = sorted((float(r["cell_stage_updates"]), float(r["l1_rho"]), float(r["cfl"])) for r in rows
                          if r["problem"] == problem and scheme_name(r) == scheme and r["status"] == "stable")
            if not runs:
                continue
            cost, error, cfl = zip(*runs)
            marker = "o" if scheme.endswith("rk3") else "^"
            ax.loglog(cost, error, marker + "-", color=colour, ms=4, lw=0.8, label=scheme)
            ax.annotate(f"{cfl[0]:g}", (cost[0], error[0]), fontsize=6, xytext=(3, 0), textcoords="offset points")
        ax.set(title=problem, xlabel="cell-stage updates (cost)", ylabel="L1 density error")
    axes[-1].legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.suptitle("accuracy against cost, stable runs only (each line: CFL 0.1 on the right to the largest "
                 "stable CFL, labelled, on the left)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def write_limits(rows, problems, schemes, path):
    limits = largest_stable_cfl(rows)
    at = {(r["problem"], scheme_name(r), float(r["cfl"])): r for r in rows}
    lines = ["| scheme | " + " | ".join(f"{p}: largest stable CFL | L1(ρ) at CFL 0.5" for p in problems) + " |",
             "| --- " * (1 + 2 * len(problems)) + "|"]
    for scheme in schemes:
        cells = []
        for problem in problems:
            run = at.get((problem, scheme, 0.5))
            l1 = f"{float(run['l1_rho']):.2e}" if run and run["status"] == "stable" else run["status"] if run else "—"
            cells += [f"{limits.get((problem, scheme), 0.0):g}", l1]
        lines.append(f"| {scheme} | " + " | ".join(cells) + " |")
    path.write_text("\n".join(lines) + "\n")


REQUIRED_COLUMNS = ("problem", "flux", "reconstruction", "integrator", "cfl", "completed",
                    "tv_excess", "cell_stage_updates")


def read_runs(path):
    """The rows of a scheme_map CSV, or exit with a message naming what is wrong."""
    with open(path) as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"scheme_map.py: {path}: not a scheme_map table (no column {', '.join(missing)})")
        rows = list(reader)
    if not rows:
        sys.exit(f"scheme_map.py: {path} holds no runs")
    for number, row in enumerate(rows, start=2):
        try:
            float(row["cfl"]), float(row["tv_excess"]), float(row["cell_stage_updates"])
        except (TypeError, ValueError):
            sys.exit(f"scheme_map.py: {path}, line {number}: cfl, tv_excess and cell_stage_updates "
                     f"must be numbers")
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("--out", default=str(ROOT / "docs" / "schemes"))
    parser.add_argument("--csv", help="read this CSV of scheme_map instead of running it")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = out / "scheme_map.csv"
    # The runs are read and checked first, and the table replaced only then: a bad --csv or a
    # failed run must not overwrite the committed table.
    if args.csv:
        source = Path(args.csv)
        if not source.is_file():
            sys.exit(f"scheme_map.py: --csv {source}: no such file")
        rows = read_runs(source)
        if source.resolve() != table.resolve():
            table.write_text(source.read_text())
    else:
        program = Path(args.build) / "bench" / "scheme_map"
        if not program.exists():
            sys.exit(f"scheme_map.py: {program} not found (build the 'scheme_map' target)")
        with tempfile.TemporaryDirectory() as scratch:
            fresh = Path(scratch) / "scheme_map.csv"
            if subprocess.run([str(program), "--out", str(fresh)]).returncode != 0:
                sys.exit(f"scheme_map.py: {program} failed; {table} is left as it was")
            rows = read_runs(fresh)
            shutil.copyfile(fresh, table)
    classify(rows)
    problems = [p for p in PROBLEMS if any(r["problem"] == p for r in rows)]  # as run (--problem)
    schemes = list(dict.fromkeys(scheme_name(r) for r in rows))
    cfls = sorted({float(r["cfl"]) for r in rows})
    write_stability_figure(rows, problems, schemes, cfls, out / "scheme_map_stability.png")
    write_cost_figure(rows, problems, schemes, out / "scheme_map_cost.png")
    write_limits(rows, problems, schemes, out / "scheme_map_limits.md")
    print(f"scheme_map.py: {len(rows)} runs, figures and limits in {out}/")


if __name__ == "__main__":
    main()
