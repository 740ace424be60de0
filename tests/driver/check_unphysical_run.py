#!/usr/bin/env python3
"""A run that goes unphysical must stop with exit code 3, name the time, cell and state, and keep
what it wrote: probes.csv (with the lines recorded so far) and summary.json (status
"unphysical: ...").

The case (cases/verification/vacuum_riemann.toml) is a Riemann problem whose two halves fly apart
at +-8 m/s with a sound speed of 0.75 m/s: the exact solution opens a vacuum, and the scheme
produces a negative pressure in the middle within a few steps. The same case with +-2 m/s (no
vacuum) runs to the end, which shows the exit 3 comes from the physics and not from the set-up.

usage: check_unphysical_run.py --cfddem EXE --mpiexec MPIEXEC --case CASE.toml --workdir DIR
                               [--ranks N]
"""

import argparse
import json
import os
import sys

from cfddem_run import fresh_directory, on_ranks, run_with_limit
from verdict import verdict

TIMEOUT_SECONDS = 120


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cfddem", required=True)
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--ranks", type=int, default=1)
    args = parser.parse_args()
    fresh_directory(args.workdir)

    def run(out_dir, speed):
        command = [args.cfddem, args.case, "--out", out_dir, "--set", f"initial.left.u=-{speed}",
                   "--set", f"initial.right.u={speed}"]
        command = on_ranks(command, args.ranks, args.mpiexec)
        print("running:", " ".join(command), flush=True)
        result = run_with_limit(command, TIMEOUT_SECONDS)
        if result is None:
            sys.exit(f"FAIL: no exit within {TIMEOUT_SECONDS} s (hang?)")
        return result

    failures = []
    control = run(os.path.join(args.workdir, "no_vacuum"), 2.0)
    if control.returncode != 0:
        failures.append(f"the control run (+-2 m/s) exited with {control.returncode}:\n"
                        f"{control.stdout}{control.stderr}")

    out_dir = os.path.join(args.workdir, "vacuum")
    result = run(out_dir, 8.0)
    output = result.stdout + result.stderr
    print(output.strip())
    if result.returncode != 3:
        failures.append(f"exit code {result.returncode}, expected 3")
    for expected in ("unphysical", "t = ", "cell (i = ", "p = ", "rho = ", out_dir):
        if expected not in output:
            failures.append(f"the message lacks {expected!r}")
    probes = os.path.join(out_dir, "probes.csv")
    summary_path = os.path.join(out_dir, "summary.json")
    if not os.path.isfile(probes):
        failures.append("probes.csv is missing")
    else:
        with open(probes) as f:
            lines = f.read().splitlines()
        print(f"probes.csv kept: {len(lines)} lines")
        if len(lines) < 3 or not lines[0].startswith("t,"):
            failures.append(f"probes.csv has only {len(lines)} lines")
    if not os.path.isfile(summary_path):
        failures.append("summary.json is missing")
    else:
        with open(summary_path) as f:
            summary = json.load(f)
        print(f"summary.json status: {summary['status']}")
        if not summary["status"].startswith("unphysical") or "t = " not in summary["status"]:
            failures.append(f"summary.json status is {summary['status']!r}")
        if not summary["cfd_steps"] > 0:
            failures.append("summary.json reports no steps before the failure")

    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
