#!/usr/bin/python3
"""Plots of a gas run from its own output files: probe pressures and the final centre line.

usage: plot_gas_run.py RESULTS_DIR   (writes probes_pressure.png and centerline.png there)
"""
import csv
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as missing:
    sys.exit(f"plot_gas_run.py: needs numpy and matplotlib ({missing}): apt install python3-numpy "
             "python3-matplotlib (scripts/setup.sh does), and run it with Debian's /usr/bin/python3 "
             "if another python3 comes first on PATH")


class RunError(Exception):
    """A results directory this script cannot plot; the message names the file."""


def read_csv(path, why_missing=""):
    if not path.is_file():
        raise RunError(f"{path}: missing{why_missing}")
    with open(path) as f:
        rows = [row for row in csv.reader(f) if row]
    if len(rows) < 2:
        raise RunError(f"{path}: no data rows")
    try:
        data = np.array(rows[1:], dtype=float)
    except ValueError as err:  # a row cut short or not numbers
        raise RunError(f"{path}: not a table of numbers ({err})") from err
    return {name: data[:, k] for k, name in enumerate(rows[0])}


def main(results):
    results = Path(results)
    if not results.is_dir():
        raise RunError(f"{results}: not a directory")
    probes = read_csv(results / "probes.csv")
    # Both read before anything is written.
    line = read_csv(results / "final_centerline.csv",
                    " (a run that stopped early writes no final centre line)")
    names = sorted({key[: -len("_p")] for key in probes if key.endswith("_p")})
    # SI units, as the files have them (the axes' own exponent labels scale them): a fixed kPa
    # read "0.0003 kPa" for Sod's p of order 1.
    fig, ax = plt.subplots(figsize=(7, 4))
    for name in names:
        ax.plot(probes["t"], probes[name + "_p"], label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p [Pa]")
    ax.set_title("Probe pressures")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(results / "probes_pressure.png", dpi=120)

    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for ax, (key, label) in zip(axes.flat, [("p", "p [Pa]"), ("rho", "rho [kg/m3]"),
                                            ("u", "u [m/s]"), ("alpha_g", "alpha_g")]):
        ax.plot(line["x"], line[key])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("x [m]")
    fig.suptitle("Centre line at the end of the run")
    fig.tight_layout()
    fig.savefig(results / "centerline.png", dpi=120)
    print(f"plots written to {results}/probes_pressure.png and centerline.png")


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if len(sys.argv) == 2 else 2)
    try:
        main(sys.argv[1])
    except RunError as error:
        sys.exit(f"plot_gas_run.py: error: {error}")
