#!/usr/bin/env python3
"""A gas-only run writes its outputs at the times docs/outputs.md gives (docs/verification.md).

The case (cases/verification/vacuum_riemann.toml at +-2 m/s, which runs to the end) is run with
output intervals that do not divide the CFL steps or t_end:
  - field snapshots (snapshots.csv and the Time values of fields.xdmf) at t = 0, at every
    multiple of output.field_interval, which the steps are shortened to meet exactly, and at t_end;
  - probes.csv and row_history.csv: one line at t = 0, then one at the first step end at or after
    each multiple k * interval (so exactly one line per multiple, less than one CFL step late);
    an interval counted from the late line instead of from k * interval would drift and lose lines.

usage: check_output_times.py --cfddem EXE --case CASE.toml --workdir DIR
"""

import argparse
import json
import math
import os
import re
import sys

from cfddem_run import fresh_directory, run_to_success
from verdict import verdict

TIMEOUT_SECONDS = 120
T_END = 0.1
FIELD_INTERVAL = 0.013
PROBE_INTERVAL = 0.007
ROW_INTERVAL = 0.011


def times_of(path, column=0):
    """One column of a CSV after its header line (row_history.csv: the x line)."""
    with open(path) as f:
        return [float(line.split(",")[column]) for line in f.read().splitlines()[1:]]


def check_periodic_lines(name, times, interval, largest_step, failures):
    """One line at t = 0, then exactly one per multiple k * interval <= t_end, within a step."""
    multiples = math.floor(T_END / interval * (1.0 + 1e-12))
    if len(times) != multiples + 1:
        failures.append(f"{name}: {len(times)} lines, expected {multiples + 1} (t = 0 and "
                        f"{multiples} multiples of {interval} s)")
    if times and times[0] != 0.0:
        failures.append(f"{name}: the first line is at t = {times[0]}, not 0")
    for k, t in enumerate(times[1:], start=1):
        due = k * interval
        if not (due * (1.0 - 1e-12) <= t <= due + largest_step * (1.0 + 1e-9)):
            failures.append(f"{name}: line {k} at t = {t:.10e}, expected in [{due:.10e}, "
                            f"{due:.10e} + one step of at most {largest_step:.3e} s]")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cfddem", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    fresh_directory(args.workdir)
    out_dir = os.path.join(args.workdir, "run")
    command = [args.cfddem, args.case, "--out", out_dir,
               "--set", "initial.left.u=-2.0", "--set", "initial.right.u=2.0",
               "--set", f"time.t_end={T_END}",
               "--set", f"output.field_interval={FIELD_INTERVAL}",
               "--set", f"output.probe_interval={PROBE_INTERVAL}",
               "--set", "output.row_history_y=0.005",
               "--set", f"output.row_history_interval={ROW_INTERVAL}"]
    run_to_success(command, TIMEOUT_SECONDS, "the run")

    failures = []
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    if summary["t_end"] != T_END and abs(summary["t_end"] - T_END) > 1e-14 * T_END:
        failures.append(f"summary t_end = {summary['t_end']}, expected {T_END}")

    # Field snapshots: exactly at 0, k * interval and t_end.
    expected = [0.0] + [k * FIELD_INTERVAL for k in range(1, math.floor(T_END / FIELD_INTERVAL) + 1)]
    expected.append(T_END)
    snapshots = times_of(os.path.join(out_dir, "snapshots.csv"), column=1)  # index,t
    if len(snapshots) != len(expected) or any(
            abs(t - e) > 1e-12 * T_END for t, e in zip(snapshots, expected)):
        failures.append(f"snapshots.csv times {snapshots}, expected {expected}")
    with open(os.path.join(out_dir, "fields.xdmf")) as f:
        xdmf_times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', f.read())]
    if len(xdmf_times) != len(expected) or any(
            abs(t - e) > 1e-11 * T_END for t, e in zip(xdmf_times, expected)):
        failures.append(f"fields.xdmf times {xdmf_times}, expected {expected}")

    # The largest step the run took bounds how late a probe or row line may be.
    largest_step = 2.0 * T_END / summary["cfd_steps"]  # generous: the steps vary little here
    check_periodic_lines("probes.csv", times_of(os.path.join(out_dir, "probes.csv")),
                         PROBE_INTERVAL, largest_step, failures)
    check_periodic_lines("row_history.csv", times_of(os.path.join(out_dir, "row_history.csv")),
                         ROW_INTERVAL, largest_step, failures)
    print(f"{summary['cfd_steps']} steps, {len(snapshots)} snapshots")

    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
