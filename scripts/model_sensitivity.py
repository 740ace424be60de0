#!/usr/bin/python3
"""What each model of the validation scene does: the 4 mm shock / particle-curtain run
(scripts/run_shock_curtain.sh) once per variant of in.curtain's physics switches, each against
the paper's numbers and against its own cost.

usage: model_sensitivity.py [--out DIR] [--np N] [--only NAME ...] [--report-only]

Writes into DIR (default results/model_sensitivity): one run directory per variant (with its
figures and validation_numbers.json), and
  model_sensitivity.csv   one row per variant: the measures below and the wall/DEM times
  model_sensitivity.md    the same as a Markdown table, differences to the paper in %
  model_sensitivity.png   particle fronts against time, and error against the DEM's time
--report-only rebuilds the three from run directories already there. A variant whose run did not
complete, or whose files lack a number, is left out with a note naming the file; one whose record
ends before the 10 ms of the time means is tabulated with a note saying where it ends.
"""
import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("model_sensitivity.py: needs matplotlib (apt install python3-matplotlib; scripts/setup.sh does)")
import numpy as np  # noqa: E402

# The scene's probes and the paper's published numbers, where the validation plots keep them.
from plot_shock_curtain import PAPER as PUBLISHED, PROBE_X  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent

# (name, what it changes, cfddem --set settings). The first is the reference, the scene as committed.
VARIANTS = [
    ("reference", "the scene's models: Ling drag with Psi (cap 0.3), pressure gradient, Gunn heat, Table 1 "
     "hooke/stiffness, coefficients refreshed every DEM step", []),
    ("psi_off", "volume-fraction factor off (Psi = 1)", ["dem.variables.volume_fraction=off"]),
    ("psi_cap_0.1", "Psi with phi capped at 0.1 instead of 0.3", ["dem.variables.phi_cap=0.1"]),
    ("psi_cap_0.2", "Psi with phi capped at 0.2 instead of 0.3", ["dem.variables.phi_cap=0.2"]),
    ("psi_cap_0.5", "Psi with phi capped at 0.5 instead of 0.3", ["dem.variables.phi_cap=0.5"]),
    ("clift_gauvin", "drag without the compressibility correction (Phi at M = 0)",
     ["dem.variables.drag_law=clift_gauvin"]),
    ("schiller_naumann", "Schiller-Naumann standard drag", ["dem.variables.drag_law=schiller_naumann"]),
    ("pgrad_off", "no pressure-gradient force on the parcels (the gas keeps alpha_g grad p)",
     ["dem.variables.pressure_gradient=off"]),
    ("alpha_g_off", "parcel volume not in the gas equations (alpha_g = 1; pressure-gradient force deposited)",
     ["dem.alpha_g_feedback=false"]),
    ("heat_off", "no heat transfer", ["dem.variables.heat=off"]),
    ("hertz", "LIGGGHTS hertz contacts (E = 1 GPa, e = 0.73)", ["dem.variables.contact=hertz"]),
    ("hooke", "LIGGGHTS hooke contacts (E = 1 GPa, e = 0.73)", ["dem.variables.contact=hooke"]),
    ("refresh_per_gas_step", "drag, pressure-gradient and heat coefficients refreshed once per gas step",
     ["dem.variables.every=1000", "dem.variables.on_update=yes"]),
    ("dem_dt_0.2us", "DEM step 0.2 us instead of 0.4 (34 steps per Table 1 contact)", ["dem.variables.dt=2e-7"]),
    ("dem_dt_0.8us", "DEM step 0.8 us instead of 0.4 (8.6 steps per Table 1 contact)", ["dem.variables.dt=8e-7"]),
]

# (column, heading, paper value or None, scale to the table's unit, unit)
MEASURES = [
    ("p_P1_reflected_plateau_Pa", "reflected at P1", PUBLISHED["p_reflected_P1_Pa"], 1e-3, "kPa"),
    ("p_P2_transmitted_xt_2ms_Pa", "transmitted (x-t, 2 ms)", PUBLISHED["p_transmitted_P2_Pa"], 1e-3, "kPa"),
    ("t_particles_at_P2_s", "particles reach P2", PUBLISHED["t_dpf_reaches_P2_s"], 1e3, "ms"),
    ("upf_4ms_m", "UPF at 4 ms", None, 1e3, "mm"),
    ("dpf_4ms_m", "DPF at 4 ms", None, 1e3, "mm"),
    ("upf_8ms_m", "UPF at 8 ms", None, 1e3, "mm"),
    ("dpf_8ms_m", "DPF at 8 ms", None, 1e3, "mm"),
    ("drag_x_N_mean", "drag per particle", PUBLISHED["drag_x_per_particle_N"], 1e3, "mN"),
    ("heat_W_mean", "heat per particle", PUBLISHED["heat_per_particle_W"], 1.0, "W"),
    ("re_mean", "Re_p", PUBLISHED["re_p"], 1.0, ""),
    ("heat_to_particles_J_per_m", "heat into particles, 10 ms", None, 1e-3, "kJ/m"),
    ("wall_s", "wall", None, 1.0, "s"),
    ("dem_s", "DEM", None, 1.0, "s"),
]


PAPER = {m[0]: m[2] for m in MEASURES if m[2] is not None}
CHARTED = [("p_P2_transmitted_xt_2ms_Pa", "o"), ("t_particles_at_P2_s", "s")]  # (measure, marker)


def run_variant(out, name, settings, ranks):
    command = ["bash", str(ROOT / "scripts" / "run_shock_curtain.sh"), "4mm", "--np", str(ranks), "--out", str(out)]
    for setting in settings:
        command += ["--set", setting]
    print(f"model_sensitivity: {name}: {' '.join(settings) or '(the defaults)'}", flush=True)
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    out.mkdir(parents=True, exist_ok=True)  # the run script may have stopped before making it
    (out / "run.log").write_text(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"model_sensitivity: variant {name} failed (exit {result.returncode}); see {out / 'run.log'}\n"
                 + result.stderr[-2000:])


WINDOW_S = 10e-3  # the time means cover t - t_impact in [0, 10 ms] (validation_numbers.json)


class Unusable(Exception):
    """A run directory the table cannot take: why, naming the file."""


def measures(out):
    """The table's row of the run in `out`; Unusable if the run did not complete or its files lack a number."""
    summary_path, numbers_path = out / "summary.json", out / "validation_numbers.json"
    try:
        summary = json.loads(summary_path.read_text())
        numbers = json.loads(numbers_path.read_text())
    except (OSError, ValueError) as error:
        raise Unusable(f"cannot read it: {error}")
    status = str(summary.get("status", "completed"))
    if status != "completed":
        raise Unusable(f"{summary_path}: the run did not complete (status: {status[:160]})")
    try:
        means = numbers["means_per_particle"]
        row = {key: numbers[key] for key in ("p_P1_reflected_plateau_Pa", "p_P2_transmitted_xt_2ms_Pa",
                                             "t_particles_at_P2_s")}
        for when in ("4ms", "8ms"):
            for front in ("upf", "dpf"):
                row[f"{front}_{when}_m"] = numbers["fronts_m"][when][front]
        row["drag_x_N_mean"] = means["drag_x_N_mean_0_10ms"]
        row["heat_W_mean"] = means["heat_W_mean_0_10ms"]
        row["re_mean"] = means["re_mean_0_10ms"]
        row["means_until_s"] = means["interval_covered_s"][1]
    except (KeyError, IndexError, TypeError) as error:
        raise Unusable(f"{numbers_path}: no {error} (written by an older or an interrupted plot_shock_curtain.py?)")
    try:
        row["heat_to_particles_J_per_m"] = summary["exchange_heat_after_impact"]
        row["wall_s"] = summary["wall_seconds"]
        row["dem_s"] = summary["wall_seconds_by_phase"]["dem"]
    except (KeyError, TypeError) as error:
        raise Unusable(f"{summary_path}: no {error}")
    # Timings compare only between runs side by side (older runs' summaries lack the time).
    row["started_utc"] = summary.get("started_utc", "unknown")
    return row


def short_record_note(name, row):
    """A line for the table's notes if the run's record ends before the 10 ms of the means, else None."""
    until = row["means_until_s"]
    # The particle record is sampled every ~15 us: its last sample before 10 ms counts as the whole window.
    if until is not None and until < WINDOW_S - 0.1e-3:
        return (f"- `{name}`: its record ends at {1e3 * until:.2f} ms after the impact, before the 10 ms window: "
                "its means are over that shorter time, and fronts after it are missing.")
    return None


def number(value, scale):
    if value is None or not np.isfinite(value):
        return "—"
    v = value * scale
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.1f}" if abs(v) >= 10 else f"{v:.3g}"


def write_table(out, rows, left_out):
    with open(out / "model_sensitivity.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["variant"] + [m[0] for m in MEASURES] + ["means_until_s", "started_utc"])
        for name, row in rows.items():
            writer.writerow([name] + [row[m[0]] for m in MEASURES] + [row["means_until_s"], row["started_utc"]])
    lines = ["| variant | " + " | ".join(f"{m[1]} [{m[4]}]" if m[4] else m[1] for m in MEASURES) + " |",
             "| --- " * (len(MEASURES) + 1) + "|",
             "| paper | " + " | ".join(number(m[2], m[3]) if m[2] else "" for m in MEASURES) + " |"]
    reference = rows.get("reference")
    for name, row in rows.items():
        cells = []
        for key, _, paper, scale, _ in MEASURES:
            cell = number(row[key], scale)
            if paper and row[key] is not None and np.isfinite(row[key]):
                cell += f" ({100 * (row[key] / paper - 1):+.0f} %)"
            elif reference is not None and name != "reference" and key not in ("wall_s", "dem_s") and \
                    row[key] is not None and np.isfinite(row[key]) and reference[key]:
                cell += f" ({100 * (row[key] / reference[key] - 1):+.0f} %)"
            cells.append(cell)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    notes = [note for note in (short_record_note(n, row) for n, row in rows.items()) if note]
    notes += [f"- `{n}`: left out, {why}" for n, why in left_out.items()]
    text = ("Differences: to the paper where it gives a number, otherwise to the `reference` variant.\n\n"
            + "\n".join(lines) + "\n\n" + "\n".join(f"- `{n}`: {d}" for n, d, _ in VARIANTS if n in rows)
            + ("\n\n**Notes**\n\n" + "\n".join(notes) if notes else "")
            + "\n\nRuns started (UTC; compare times only of runs side by side): "
            + ", ".join(f"{n} {row['started_utc']}" for n, row in rows.items()) + "\n")
    (out / "model_sensitivity.md").write_text(text)


def read_fronts(out):
    with open(out / "particles.csv") as f:
        table = list(csv.DictReader(f))
    t_impact = json.loads((out / "summary.json").read_text())["t_impact"]
    t = np.array([float(r["t"]) for r in table]) - t_impact
    return t, np.array([float(r["upf"]) for r in table]), np.array([float(r["dpf"]) for r in table])


def write_figure(out, rows):
    fig, (fronts, cost) = plt.subplots(1, 2, figsize=(13, 5))
    colours = plt.cm.tab20(np.linspace(0, 1, max(len(rows), 2)))
    for colour, name in zip(colours, rows):
        t, upf, dpf = read_fronts(out / name)
        late = t >= 0
        width = 2.5 if name == "reference" else 1.2
        fronts.plot(1e3 * t[late], 1e3 * dpf[late], color=colour, lw=width, label=name)
        fronts.plot(1e3 * t[late], 1e3 * upf[late], color=colour, lw=width, ls="--")
        row = rows[name]
        for key, marker in CHARTED:
            if row[key] is not None:  # without alpha_g feedback no probe sees the particles
                cost.plot(row["dem_s"], 100 * (row[key] / PAPER[key] - 1), marker, color=colour, ms=8)
        labelled = next((key for key, _ in CHARTED if row[key] is not None), None)
        if labelled:
            cost.annotate(name, (row["dem_s"], 100 * (row[labelled] / PAPER[labelled] - 1)), fontsize=7,
                          xytext=(4, 4), textcoords="offset points")
    fronts.axhline(1e3 * PROBE_X["P2"], color="k", lw=0.6, ls=":")
    fronts.text(0.2, 1e3 * PROBE_X["P2"] + 7, "P2", fontsize=8)
    fronts.set(xlabel="t − t_impact [ms]", ylabel="front x [mm]", title="DPF (solid) and UPF (dashed)")
    fronts.legend(fontsize=7)
    cost.axhline(0, color="k", lw=0.6)
    headings = {m[0]: (m[1], m[3], m[4]) for m in MEASURES}
    for key, marker in CHARTED:
        heading, scale, unit = headings[key]
        cost.plot([], [], marker, color="grey", label=f"{heading} (paper {PAPER[key] * scale:g} {unit})")
    cost.set(xlabel="DEM time of the run (LIGGGHTS with the gas fixes) [s]", ylabel="difference to the paper [%]", title="accuracy against cost")
    cost.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "model_sensitivity.png", dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(ROOT / "results" / "model_sensitivity"))
    parser.add_argument("--np", type=int, default=1, dest="ranks")
    parser.add_argument("--only", nargs="+", metavar="NAME")
    parser.add_argument("--report-only", action="store_true")
    args = parser.parse_args()
    if args.ranks < 1:
        sys.exit(f"model_sensitivity: --np {args.ranks}: must be a positive integer")
    names = [v[0] for v in VARIANTS]
    unknown = sorted(set(args.only or []) - set(names))
    if unknown:
        sys.exit(f"model_sensitivity: --only: unknown variant(s) {', '.join(unknown)} (known: {', '.join(names)})")
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    chosen = [v for v in VARIANTS if not args.only or v[0] in args.only]
    if not args.report_only:
        for name, _, settings in chosen:
            run_variant(out / name, name, settings, args.ranks)
    rows, left_out = {}, {}
    for name, _, _ in VARIANTS:
        if args.only and name not in args.only:
            continue
        if (out / name).is_dir() and not (out / name / "validation_numbers.json").exists():
            left_out[name] = f"{out / name}: no validation_numbers.json (the run failed or was not plotted; see its run.log)"
            print(f"model_sensitivity: variant {name} left out: {left_out[name]}", file=sys.stderr)
        elif (out / name / "validation_numbers.json").exists():
            try:
                rows[name] = measures(out / name)
            except Unusable as why:
                left_out[name] = str(why)
                print(f"model_sensitivity: variant {name} left out: {why}", file=sys.stderr)
    for name, row in rows.items():
        note = short_record_note(name, row)
        if note:
            print(f"model_sensitivity: {note[2:]}", file=sys.stderr)
    if not rows:
        sys.exit(f"model_sensitivity: no finished variant in {out}")
    write_table(out, rows, left_out)
    write_figure(out, rows)
    print(f"model_sensitivity: {len(rows)} variants; table and figure in {out}/")


if __name__ == "__main__":
    main()
