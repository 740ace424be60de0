#!/usr/bin/env python3
"""Runs one case with cfddem on several MPI rank counts and checks that the outputs agree.

Every cell is computed by the same operations on the same numbers whatever the slab split, so
final_centerline.csv and probes.csv should be byte-identical. That holds when the compiler does
not contract a*b + c into fused multiply-adds (-ffp-contract=off): with GCC's default contraction
under -march=native, a loop's vectorised body and its scalar remainder round differently, and the
remainder's position depends on the slab width, so the files then differ in the last printed
digits of small values (measured: <= 1.6e-12 m/s in v). Hence two levels:
  --bitwise: the files must be byte-identical (CMake passes it when -ffp-contract=off is set);
  default:   byte-identical, or else every column equal to 1e-11 of the largest magnitude of its
             quantity in the file (u and v count as one quantity); the differences are printed.
Summary totals are summed in a different order on each split, so they are compared to 1e-12.
The flow must also be non-trivial, so that agreement means something.

usage: compare_ranks.py --cfddem EXE --mpiexec MPIEXEC --case CASE.toml --workdir DIR
                        --ranks 1 2 [3] [--set key=value]... [--bitwise]
"""

import argparse
import json
import os
import sys

from cfddem_run import fresh_directory, on_ranks, run_to_success
from verdict import verdict

TIMEOUT_SECONDS = 300


def run(args, ranks, out_dir):
    command = [args.cfddem, args.case, "--out", out_dir]
    for assignment in args.set or []:
        command += ["--set", assignment]
    run_to_success(on_ranks(command, ranks, args.mpiexec), TIMEOUT_SECONDS, f"{ranks} rank(s)")


def read_csv(path):
    """Rows of numbers, header skipped."""
    with open(path) as f:
        return [[float(v) for v in line.split(",")] for line in f.read().splitlines()[1:]]


def column_quantities(path):
    """The quantity of each column (probe columns are NAME_QUANTITY); u and v share one scale."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    quantities = []
    for name in header:
        quantity = next((q for q in ("alpha_g", "rho", "p", "T", "u", "v")
                         if name == q or name.endswith("_" + q)), name)
        quantities.append("velocity" if quantity in ("u", "v") else quantity)
    return quantities


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cfddem", required=True)
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--ranks", type=int, nargs="+", required=True)
    parser.add_argument("--set", action="append")
    parser.add_argument("--bitwise", action="store_true")
    args = parser.parse_args()

    fresh_directory(args.workdir)
    outputs = {}
    for ranks in args.ranks:
        out_dir = os.path.join(args.workdir, f"ranks_{ranks}")
        run(args, ranks, out_dir)
        outputs[ranks] = out_dir

    failures = []
    reference = args.ranks[0]
    ref_dir = outputs[reference]
    with open(os.path.join(ref_dir, "summary.json")) as f:
        ref_summary = json.load(f)

    # The flow is not trivial: pressure along the centreline varies by more than 10 %.
    centreline = read_csv(os.path.join(ref_dir, "final_centerline.csv"))
    p = [row[4] for row in centreline]
    print(f"centreline p: {min(p):.6g} .. {max(p):.6g} Pa over {len(p)} cells")
    if not max(p) > 1.1 * min(p):
        failures.append("the reference flow is trivial (centreline p varies by < 10 %)")
    probes = read_csv(os.path.join(ref_dir, "probes.csv"))
    print(f"probes.csv: {len(probes)} lines of {len(probes[0])} columns")
    if len(probes) < 3:
        failures.append("probes.csv has fewer than 3 lines")

    for ranks in args.ranks[1:]:
        out_dir = outputs[ranks]
        for name in ("final_centerline.csv", "probes.csv"):
            with open(os.path.join(ref_dir, name), "rb") as f:
                a = f.read()
            with open(os.path.join(out_dir, name), "rb") as f:
                b = f.read()
            if a == b:
                print(f"{name}: {ranks} ranks identical to {reference} rank(s) ({len(a)} bytes)")
                continue
            x, y = read_csv(os.path.join(ref_dir, name)), read_csv(os.path.join(out_dir, name))
            if len(x) != len(y) or any(len(a) != len(b) for a, b in zip(x, y)):
                failures.append(f"{name}: {ranks} ranks: different shape from {reference} rank(s)")
                continue
            differences = [max(c) for c in zip(*[[abs(u - v) for u, v in zip(a, b)]
                                                  for a, b in zip(x, y)])]
            # Scale of a column: the largest magnitude of its quantity anywhere in the file.
            magnitudes = [max(c) for c in zip(*[[abs(u) for u in a] for a in x])]
            quantities = column_quantities(os.path.join(ref_dir, name))
            scales = [max(m for m, q in zip(magnitudes, quantities) if q == quantity)
                      for quantity in quantities]
            worst = max(range(len(differences)),
                        key=lambda k: differences[k] / scales[k] if scales[k] > 0 else 0.0)
            detail = (f"largest difference {differences[worst]:.3e} in column {worst} "
                      f"({quantities[worst]}, scale {scales[worst]:.3e})")
            within = all(d <= 1e-11 * s for d, s in zip(differences, scales))
            if args.bitwise or not within:
                failures.append(f"{name}: {ranks} ranks differ from {reference} rank(s): {detail}")
            else:
                print(f"{name}: {ranks} ranks not byte-identical to {reference} rank(s) but equal "
                      f"to 1e-11 of each quantity's scale ({detail})")
        with open(os.path.join(out_dir, "summary.json")) as f:
            summary = json.load(f)
        if summary["ranks"] != ranks:
            failures.append(f"summary.json of the {ranks}-rank run says ranks = {summary['ranks']}")
        if summary["status"] != "completed" or summary["cfd_steps"] != ref_summary["cfd_steps"]:
            failures.append(f"{ranks} ranks: status {summary['status']}, steps {summary['cfd_steps']}"
                            f" (reference {ref_summary['cfd_steps']})")
        for key in ("gas_mass_end", "gas_momentum_x_end", "gas_momentum_y_end", "gas_energy_end"):
            scale = max(abs(ref_summary[key]), abs(ref_summary["gas_mass_end"]) * 1.0)
            if abs(summary[key] - ref_summary[key]) > 1e-12 * scale:
                failures.append(f"{ranks} ranks: {key} = {summary[key]!r}, reference {ref_summary[key]!r}")

    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
