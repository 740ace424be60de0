#!/usr/bin/python3
"""Accuracy against cost of the gas fixes' refresh interval `every N`.

Accuracy: the single-parcel test (a parcel released from rest into the Mach 1.66 post-shock
stream, 2 ms, dt = 1e-7 s, against RK4) run at each N; its largest |u_p - u_ODE| and
|T_p - T_ODE|. Cost: bench_fixes' BM_FixCost (the extra time of a DEM step with the three fixes,
3 025 and 30 276 parcels) at the same N, and BM_ArithmeticFloor (the models' arithmetic alone at
every step, with and without the per-step output values) as the reference it is charted against.
Writes refresh_tradeoff.csv, refresh_tradeoff_floor.csv and refresh_tradeoff.png.

usage: bench/fixes_tradeoff.py BUILD_DIR [--out DIR] [--every 1,2,5,10,20,50,100] [--min-time S]
The cost benchmark covers N = 1, 2, 5, 10, 20, 50, 100; other N get an accuracy but no cost."""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("fixes_tradeoff.py: needs matplotlib (apt install python3-matplotlib; scripts/setup.sh does)")

ERROR_LINE = re.compile(r"every (\d+): largest \|v - v_ode\| = (\S+) m/s .*\|T - T_ode\| = (\S+) K")


def single_parcel_errors(build, intervals):
    """{N: (velocity error [m/s], temperature error [K])} from the single-parcel test."""
    test = os.path.join(build, "tests", "fixes", "test_liggghts_fixes")
    env = dict(os.environ, CFDDEM_SINGLE_PARCEL_EVERY=",".join(str(n) for n in intervals))
    run = subprocess.run([test, "--gtest_filter=RefreshInterval/SingleParcel.*"], env=env,
                         capture_output=True, text=True)
    errors = {int(m[1]): (float(m[2]), float(m[3])) for m in ERROR_LINE.finditer(run.stdout)}
    if len(errors) != len(intervals):
        sys.exit(f"fixes_tradeoff: {test} did not print an error for every N:\n"
                 f"{run.stdout[-2000:]}{run.stderr[-2000:]}")
    if run.returncode != 0:
        print("fixes_tradeoff: note: the error exceeded the test's tolerance at some N", file=sys.stderr)
    return errors


def fix_costs(build, min_time):
    """{(parcels, N): cost [%]} from bench_fixes' BM_FixCost and {(parcels, outputs): cost [%]}
    from its BM_ArithmeticFloor, in one run."""
    bench = os.path.join(build, "bench_fixes")
    run = subprocess.run([bench, "--benchmark_filter=BM_FixCost|BM_ArithmeticFloor",
                          f"--benchmark_min_time={min_time}", "--benchmark_format=json"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"fixes_tradeoff: {bench} failed:\n{run.stderr[-2000:]}")
    costs, floors = {}, {}
    for b in json.loads(run.stdout)["benchmarks"]:
        every = re.match(r"BM_FixCost/parcels:\d+/every:(\d+)/", b["name"])
        floor = re.match(r"BM_ArithmeticFloor/parcels:\d+/outputs:([01])/", b["name"])
        if every:
            costs[(int(b["parcels"]), int(every[1]))] = b["cost_percent"]
        elif floor:
            floors[(int(b["parcels"]), int(floor[1]))] = b["cost_percent"]
    return costs, floors


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("--out", default=".")
    parser.add_argument("--every", default="1,2,5,10,20,50,100")
    parser.add_argument("--min-time", type=float, default=4.0)
    args = parser.parse_args()
    try:
        intervals = sorted({int(n) for n in args.every.split(",")})
    except ValueError:
        sys.exit(f"fixes_tradeoff: --every expects integers separated by commas, got '{args.every}'")
    if not intervals or intervals[0] < 1:
        sys.exit(f"fixes_tradeoff: --every expects positive integers, got '{args.every}'")
    for program in ("bench_fixes", os.path.join("tests", "fixes", "test_liggghts_fixes")):
        if not os.path.exists(os.path.join(args.build, program)):
            sys.exit(f"fixes_tradeoff: {os.path.join(args.build, program)} not found (build first: "
                     "make -C BUILD_DIR)")
    os.makedirs(args.out, exist_ok=True)

    errors = single_parcel_errors(args.build, intervals)
    costs, floors = fix_costs(args.build, args.min_time)
    parcel_counts = sorted({p for p, _ in costs})

    table = os.path.join(args.out, "refresh_tradeoff.csv")
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["every", "velocity_error_m_per_s", "temperature_error_K"] +
                   [f"cost_percent_{p}_parcels" for p in parcel_counts])
        for n in intervals:
            w.writerow([n, *errors[n]] + [costs.get((p, n), "") for p in parcel_counts])
    floor_table = os.path.join(args.out, "refresh_tradeoff_floor.csv")
    with open(floor_table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["parcels", "with_output_values", "cost_percent"])
        for (p, outputs), cost in sorted(floors.items()):
            w.writerow([p, outputs, cost])

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for p, marker, colour in zip(parcel_counts, "os^", ["C0", "C1", "C2"]):
        ns = [n for n in intervals if (p, n) in costs]
        ax.plot([costs[(p, n)] for n in ns], [errors[n][0] for n in ns], marker=marker, color=colour,
                label=f"{p} parcels")
        for n in ns:
            ax.annotate(f"{n}", (costs[(p, n)], errors[n][0]), textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        for outputs, style in ((0, "--"), (1, "-.")):
            if (p, outputs) in floors:
                what = "+ outputs" if outputs else "alone"
                ax.axvline(floors[(p, outputs)], color=colour, linestyle=style, linewidth=0.8,
                           label=f"{p}: arithmetic {what}, every step")
    ax.axvline(30.0, color="grey", linestyle=":", label="cost goal 30 %")
    ax.set_yscale("log")
    ax.set_xlabel("extra time of a DEM step with the three fixes [%]")
    ax.set_ylabel("single parcel: largest |u_p - u_ODE| [m/s]")
    ax.set_title("Refresh interval `every N` (labels): cost against accuracy")
    ax.legend(fontsize=7)
    fig.tight_layout()
    figure = os.path.join(args.out, "refresh_tradeoff.png")
    fig.savefig(figure, dpi=120)
    print(f"fixes_tradeoff: wrote {table}, {floor_table} and {figure}")
    for written in (table, floor_table):
        with open(written) as f:
            print(f.read(), end="")


if __name__ == "__main__":
    main()
