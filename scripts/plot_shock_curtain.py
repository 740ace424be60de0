#!/usr/bin/python3
"""Figures, validation numbers and energy budget of a shock / particle-curtain run.

usage: plot_shock_curtain.py RESULTS_DIR [--experiment FILE] [--nz 1447]

Reads the run's own files in RESULTS_DIR (summary.json is required, and its status must be
'completed' unless --incomplete is given; probes.csv,
row_history.csv, particles.csv, snapshots.csv + fields_NNNN.h5 + parcels_NNNN.csv are each
optional: a figure whose input is missing is skipped with a printed note) and writes there:
  fig3_xt_pressure.png        x-t diagram of the top-wall pressure with UPF/DPF and P1/P2
  fig4_probe_pressure.png     p(t) at P1 and P2 with the published and ideal-gas levels
  fig5_fronts.png             UPF/DPF vs time, DPF arrival at P2
  fig6_pressure_snapshots.png pressure near the curtain for every snapshot after impact
  fig7_forces.png             drag, pressure-gradient and contact force per particle vs time
  fig8_heat_re.png            Re_p, particle temperature and heat flux per particle vs time
  fig9_vs_height.png          drag, pressure-gradient force and heat vs initial height at ~1 ms
  validation_numbers.json     plateaus, arrival times, fronts, means (SI; times are t - t_impact)
  energy_budget.json          energy through the left boundary and what the particles took
Times on the figures are t - t_impact in ms (t_impact from summary.json). --experiment FILE is
a CSV with columns probe,t_ms,p_kPa (probe = P1 or P2, t_ms = t - t_impact) drawn over fig4.
--nz (real particles per parcel per metre of depth) is only used for the heat cross-check of the
energy budget. Per-particle quantities (particles.csv means, parcels_NNNN.csv columns) are taken
as per real particle, as the solver writes them.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

try:  # the numbers need numpy only; without matplotlib the figures are skipped
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None

# ---- the scene and the paper's published numbers (DESIGN.md section 4) ------------------------
PROBE_X = {"P1": -0.732, "P2": 0.608}
P_AMBIENT = 101325.0
PAPER = {
    "p_incident_Pa": 310e3, "p_reflected_P1_Pa": 650e3, "p_transmitted_P2_Pa": 200e3,
    "transmitted_to_incident": 0.65, "t_transmitted_shock_leaves_curtain_s": 0.05e-3,
    "t_dpf_reaches_P2_s": 8.5e-3, "drag_x_per_particle_N": 0.01, "heat_per_particle_W": 2.0,
    "re_p": 5.0e4, "heat_fraction_of_incoming_energy_flux": 0.12,
}
IDEAL_GAS = {"p_incident_Pa": 308.9e3, "p_rigid_wall_reflection_Pa": 798e3}
CURTAIN_DOWNSTREAM_X = 0.03
FRONT_TIMES_S = [1e-3, 2e-3, 4e-3, 6e-3, 8e-3, 10e-3]
MEAN_WINDOW_S = (0.0, 10e-3)
ARRIVAL_FACTOR = 1.2
INCIDENT_SETTLE_S = 0.1e-3
PROVISIONAL_WINDOW_S = 0.1e-3
PLATEAU_WINDOW_S = 0.5e-3
SNAPSHOT_X_RANGE = (-0.2, 0.8)
# Particles "reach" a probe when its cell's alpha_g first drops by more than this (round-off of
# the deposition is ~1e-16).
ALPHA_ARRIVAL = 1e-6
# The paper reads the transmitted pressure off its x-t diagram (Fig. 3) at this time.
XT_TRANSMITTED_TIME_S = 2e-3
# Contact statistics over the snapshots in (0, CONTACT_WINDOW_S] (those at 0.01, 0.45, 1 and 2 ms,
# each a DEM step or so late); a parcel is in contact when |contact_x| exceeds CONTACT_FLOOR_N
# (round-off of f - drag - pgrad is ~1e-18 N).
CONTACT_WINDOW_S = 2.5e-3
CONTACT_FLOOR_N = 1e-9


class RunError(Exception):
    """A required file or key is missing or malformed; the message names it."""


def note(text):
    print(f"plot_shock_curtain: {text}")


# ---- reading ------------------------------------------------------------------------------------

def _load_numbers(f, path):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an empty body is reported as None below, not warned
        try:
            return np.loadtxt(f, delimiter=",", ndmin=2)
        except ValueError as err:
            raise RunError(f"{path}: not a numeric CSV ({err})") from err


def read_table(path):
    """CSV with a header line -> dict of float columns; None if the file is missing/empty."""
    path = Path(path)
    if not path.exists():
        return None
    with open(path) as f:
        header = [h.strip() for h in f.readline().strip().split(",")]
        data = _load_numbers(f, path)
    if data.size == 0 or header == [""]:
        return None
    if data.shape[1] != len(header):
        raise RunError(f"{path}: rows have {data.shape[1]} values, the header {len(header)} names")
    return {name: data[:, k] for k, name in enumerate(header)}


def read_row_history(path):
    """row_history.csv: first line x,<x0>,..., then <t>,<p0>,... -> (x, t, p[t][x])."""
    path = Path(path)
    if not path.exists():
        return None
    with open(path) as f:
        first = f.readline().strip().split(",")
        if first[0].strip() != "x":
            raise RunError(f"{path}: first line must start with 'x,'")
        x = np.array(first[1:], dtype=float)
        data = _load_numbers(f, path)
    if data.size == 0:
        return None
    if data.shape[1] != len(x) + 1:
        raise RunError(f"{path}: rows have {data.shape[1] - 1} values, the x line {len(x)}")
    return x, data[:, 0], data[:, 1:]


class Run:
    """Everything a run wrote; optional parts are None when absent."""

    def __init__(self, directory, allow_incomplete=False):
        self.dir = Path(directory)
        if not self.dir.is_dir():
            raise RunError(f"{self.dir}: not a directory")
        summary_path = self.dir / "summary.json"
        if not summary_path.exists():
            raise RunError(f"{summary_path}: missing (needed for t_impact and the grid)")
        try:
            self.summary = json.loads(summary_path.read_text())
        except json.JSONDecodeError as err:
            raise RunError(f"{summary_path}: not valid JSON ({err})") from err
        if not isinstance(self.summary, dict):
            raise RunError(f"{summary_path}: not a JSON object")
        # A run that stopped early (unphysical, an error) covers only part of the window the
        # numbers and figures are about; they would read as the scene's.
        status = str(self.summary.get("status", "completed"))
        if status != "completed" and not allow_incomplete:
            raise RunError(f"{summary_path}: the run did not complete (status: {status[:160]}); "
                           f"pass --incomplete to plot what it wrote up to t = "
                           f"{self.summary.get('t_end', '?')} s")
        t_impact = self.summary.get("t_impact")
        if t_impact is None:
            note("summary.json has no t_impact: times are absolute (t_impact = 0)")
            t_impact = 0.0
        try:
            self.t_impact = float(t_impact)
        except (TypeError, ValueError):
            raise RunError(f"{summary_path}: t_impact = {t_impact!r} is not a number") from None
        self.p_ambient = float(self.summary.get("p_ambient", P_AMBIENT))
        self.probe_x = dict(PROBE_X)
        self.probes = read_table(self.dir / "probes.csv")
        self.particles = read_table(self.dir / "particles.csv")
        self.row = read_row_history(self.dir / "row_history.csv")
        index = read_table(self.dir / "snapshots.csv")
        self.snapshots = []
        if index is not None:
            for k, t in zip(index["index"].astype(int), index["t"]):
                self.snapshots.append((int(k), float(t)))

    def rel_ms(self, t):
        return (np.asarray(t, float) - self.t_impact) * 1e3

    def grid(self):
        try:
            return (float(self.summary["x_min"]), float(self.summary["x_max"]),
                    float(self.summary["y_min"]), float(self.summary["y_max"]),
                    int(self.summary["nx"]), int(self.summary["ny"]))
        except KeyError as err:
            raise RunError(f"{self.dir / 'summary.json'}: key {err} missing (grid extent)") from err

    def field(self, k, name="p"):
        import h5py
        path = self.dir / f"fields_{k:04d}.h5"
        if not path.exists():
            return None
        with h5py.File(path, "r") as f:
            if name not in f:
                raise RunError(f"{path}: no dataset '{name}'")
            return np.array(f[name])

    def parcels(self, k):
        return read_table(self.dir / f"parcels_{k:04d}.csv")


# ---- extraction ---------------------------------------------------------------------------------

def first_crossing(t, p, threshold, after=-math.inf):
    """First time >= after at which p rises above threshold (linear interpolation between the
    samples around the crossing); None if it never does."""
    above = np.nonzero((p > threshold) & (t >= after))[0]
    if len(above) == 0:
        return None
    k = int(above[0])
    if k == 0 or t[k - 1] < after or p[k - 1] > threshold:
        return float(t[k])
    frac = (threshold - p[k - 1]) / (p[k] - p[k - 1])
    return float(t[k - 1] + frac * (t[k] - t[k - 1]))


def window_median(t, p, start, end):
    sel = (t >= start) & (t <= end)
    return float(np.median(p[sel])) if sel.any() else None


def interp_or_none(t, y, at):
    if len(t) == 0 or at < t[0] or at > t[-1]:
        return None
    return float(np.interp(at, t, y))


def time_mean(t, y, start, end):
    """Trapezoidal time average of y over [start, end] within the record; None if < 2 samples."""
    sel = (t >= start) & (t <= end)
    if np.count_nonzero(sel) < 2:
        return None, None
    ts, ys = t[sel], y[sel]
    return float(np.trapz(ys, ts) / (ts[-1] - ts[0])), [float(ts[0]), float(ts[-1])]


def rel(run, t):
    return None if t is None else float(t - run.t_impact)


def extract_numbers(run):
    """validation_numbers.json content (SI; every time is t - t_impact in s)."""
    thr_amb = ARRIVAL_FACTOR * run.p_ambient
    out = {"definitions": {
        "times": "all t_* values are t - t_impact in seconds; t_impact from summary.json",
        "arrival": f"first time p > {ARRIVAL_FACTOR} * p_ambient ({thr_amb:.0f} Pa), linear "
                   "interpolation between the two samples around the crossing",
        "p_P1_incident_plateau_Pa": f"median of p at P1 over [t_P1_incident_arrival + "
                                    f"{INCIDENT_SETTLE_S * 1e3:g} ms, t_P1_reflected_arrival)",
        "t_P1_reflected_arrival_s": f"first time after t_P1_incident_arrival + "
                                    f"{INCIDENT_SETTLE_S * 1e3:g} ms at which p at P1 exceeds "
                                    f"{ARRIVAL_FACTOR} x the incident plateau (found first with a "
                                    f"provisional plateau = median over the {PROVISIONAL_WINDOW_S * 1e3:g}"
                                    " ms after the settle time, then once more with the plateau)",
        "p_P1_reflected_plateau_Pa": f"median of p at P1 over [t_P1_reflected_arrival, "
                                     f"t_P1_reflected_arrival + {PLATEAU_WINDOW_S * 1e3:g} ms]",
        "p_P2_transmitted_plateau_Pa": f"median of p at P2 over [t_P2_transmitted_arrival, "
                                       f"t_P2_transmitted_arrival + {PLATEAU_WINDOW_S * 1e3:g} ms]",
        "transmitted_to_incident": "p_P2_transmitted_plateau_Pa / p_P1_incident_plateau_Pa",
        "t_dpf_reaches_P2_s": f"first time the largest parcel x (particles.csv dpf) >= P2 x "
                              f"({run.probe_x['P2']} m), interpolated; null if never",
        "t_particles_at_P2_s": f"first time alpha_g in the P2 probe's cell (probes.csv P2_alpha_g) "
                               f"falls below 1 - {ALPHA_ARRIVAL:g}: particles arrive at the top-wall "
                               "probe (the paper's 'particles reach P2'); null if never",
        "p_P2_transmitted_xt_2ms_Pa": "median top-wall pressure (row_history.csv) at the sample "
                                      f"nearest t - t_impact = {XT_TRANSMITTED_TIME_S * 1e3:g} ms "
                                      "over the cells between the DPF (particles.csv) and the "
                                      "transmitted shock (the largest x where p > "
                                      f"{ARRIVAL_FACTOR} p_ambient): the paper's reading of its x-t "
                                      "diagram",
        "contact_in_contact_N": "|contact_x| of the parcels in contact (|contact_x| > "
                                f"{CONTACT_FLOOR_N:g} N) in the snapshots with 0 < t - t_impact <= "
                                f"{CONTACT_WINDOW_S * 1e3:g} ms (samples = parcels x snapshots): 99th "
                                "percentile and largest, "
                                "against the mean |drag_x| of all parcels in those snapshots",
        "fronts": "upf/dpf [m] = smallest/largest parcel x, interpolated in particles.csv at the "
                  "listed t - t_impact; null outside the record",
        "means": f"trapezoidal time means of particles.csv columns (per real particle) over "
                 f"t - t_impact in [{MEAN_WINDOW_S[0] * 1e3:g}, {MEAN_WINDOW_S[1] * 1e3:g}] ms, "
                 "restricted to the record (the interval actually covered is given); *_at_1ms "
                 "interpolated at 1 ms",
        "t_shock_emergence_s": f"first time the top-wall pressure (row_history.csv) in the cell "
                               f"nearest x = {CURTAIN_DOWNSTREAM_X} m exceeds {ARRIVAL_FACTOR} * "
                               "p_ambient",
    }, "p_ambient_Pa": run.p_ambient, "probe_x_m": run.probe_x, "paper": PAPER,
        "ideal_gas_Mach_1.66": IDEAL_GAS}

    keys = ["t_P1_incident_arrival_s", "p_P1_incident_plateau_Pa", "t_P1_reflected_arrival_s",
            "p_P1_reflected_plateau_Pa", "t_P2_transmitted_arrival_s", "p_P2_transmitted_plateau_Pa",
            "transmitted_to_incident"]
    out.update({k: None for k in keys})
    windows = {}
    pr = run.probes
    if pr is not None and "P1_p" in pr:
        t, p = pr["t"], pr["P1_p"]
        ta = first_crossing(t, p, thr_amb)
        if ta is not None:
            start = ta + INCIDENT_SETTLE_S
            provisional = window_median(t, p, start, start + PROVISIONAL_WINDOW_S)
            tr = first_crossing(t, p, ARRIVAL_FACTOR * provisional, start) if provisional else None
            inc = window_median(t, p, start, tr if tr is not None else t[-1])
            if inc is not None:
                tr2 = first_crossing(t, p, ARRIVAL_FACTOR * inc, start)
                if tr2 is not None:
                    tr = tr2
                    inc = window_median(t, p, start, tr)
            out["t_P1_incident_arrival_s"] = rel(run, ta)
            out["p_P1_incident_plateau_Pa"] = inc
            windows["P1_incident"] = [start, tr if tr is not None else float(t[-1])]
            if tr is not None:
                out["t_P1_reflected_arrival_s"] = rel(run, tr)
                out["p_P1_reflected_plateau_Pa"] = window_median(t, p, tr, tr + PLATEAU_WINDOW_S)
                windows["P1_reflected"] = [tr, tr + PLATEAU_WINDOW_S]
    if pr is not None and "P2_p" in pr:
        t, p = pr["t"], pr["P2_p"]
        ta = first_crossing(t, p, thr_amb)
        if ta is not None:
            out["t_P2_transmitted_arrival_s"] = rel(run, ta)
            out["p_P2_transmitted_plateau_Pa"] = window_median(t, p, ta, ta + PLATEAU_WINDOW_S)
            windows["P2_transmitted"] = [ta, ta + PLATEAU_WINDOW_S]
    if out["p_P2_transmitted_plateau_Pa"] and out["p_P1_incident_plateau_Pa"]:
        out["transmitted_to_incident"] = (out["p_P2_transmitted_plateau_Pa"]
                                          / out["p_P1_incident_plateau_Pa"])
    out["plateau_windows_s"] = {k: [rel(run, a), rel(run, b)] for k, (a, b) in windows.items()}

    out["t_dpf_reaches_P2_s"] = None
    out["fronts_m"] = None
    out["means_per_particle"] = None
    parts = run.particles
    if parts is not None:
        tr_ = parts["t"] - run.t_impact
        out["t_dpf_reaches_P2_s"] = first_crossing(tr_, parts["dpf"], run.probe_x["P2"] - 1e-12)
        out["fronts_m"] = {f"{ts * 1e3:g}ms": {"upf": interp_or_none(tr_, parts["upf"], ts),
                                               "dpf": interp_or_none(tr_, parts["dpf"], ts)}
                           for ts in FRONT_TIMES_S}
        means = {}
        for col, name in [("drag_x_mean", "drag_x_N"), ("re_mean", "re"), ("heat_mean", "heat_W"),
                          ("pgrad_x_mean", "pgrad_x_N"), ("contact_x_mean", "contact_x_N"),
                          ("T_mean", "T_K")]:
            if col not in parts:
                continue
            m, covered = time_mean(tr_, parts[col], *MEAN_WINDOW_S)
            means[name + "_mean_0_10ms"] = m
            means[name + "_at_1ms"] = interp_or_none(tr_, parts[col], 1e-3)
            means["interval_covered_s"] = covered
        out["means_per_particle"] = means

    out["t_particles_at_P2_s"] = None
    if pr is not None and "P2_alpha_g" in pr:
        out["t_particles_at_P2_s"] = rel(run, first_crossing(pr["t"], 1.0 - pr["P2_alpha_g"],
                                                             ALPHA_ARRIVAL))
    out["p_P2_transmitted_xt_2ms_Pa"] = None
    out["transmitted_xt_2ms_to_incident"] = None
    if run.row is not None and parts is not None:
        x, t, p = run.row
        k = int(np.argmin(np.abs(t - run.t_impact - XT_TRANSMITTED_TIME_S)))
        dpf = interp_or_none(parts["t"] - run.t_impact, parts["dpf"], XT_TRANSMITTED_TIME_S)
        shocked = np.nonzero(p[k] > thr_amb)[0]
        if dpf is not None and len(shocked):
            between = (x > dpf) & (x < x[shocked[-1]])
            if between.any():
                out["p_P2_transmitted_xt_2ms_Pa"] = float(np.median(p[k][between]))
                if out["p_P1_incident_plateau_Pa"]:
                    out["transmitted_xt_2ms_to_incident"] = (out["p_P2_transmitted_xt_2ms_Pa"]
                                                             / out["p_P1_incident_plateau_Pa"])
    out["contact_in_contact_N"] = contact_statistics(run)

    out["t_shock_emergence_s"] = None
    out["x_emergence_cell_m"] = None
    if run.row is not None:
        x, t, p = run.row
        k = int(np.argmin(np.abs(x - CURTAIN_DOWNSTREAM_X)))
        out["x_emergence_cell_m"] = float(x[k])
        out["t_shock_emergence_s"] = rel(run, first_crossing(t, p[:, k], thr_amb))
    return out


def contact_statistics(run):
    """See the definition of contact_in_contact_N; None without snapshots in the window."""
    contact, drag, used = [], [], []
    for k, t in run.snapshots:
        if not 0.0 < t - run.t_impact <= CONTACT_WINDOW_S:
            continue
        parc = run.parcels(k)
        if parc is None or "contact_x" not in parc or "drag_x" not in parc:
            continue
        c = np.abs(parc["contact_x"])
        contact.append(c[c > CONTACT_FLOOR_N])
        drag.append(np.abs(parc["drag_x"]))
        used.append((t - run.t_impact) * 1e3)
    if not used:
        return None
    c = np.concatenate(contact)
    mean_drag = float(np.mean(np.concatenate(drag)))
    return {"snapshots_ms": used, "samples_in_contact": int(len(c)),
            "p99": float(np.percentile(c, 99)) if len(c) else None,
            "max": float(c.max()) if len(c) else None, "mean_abs_drag": mean_drag}


def energy_budget(run, nz):
    s = run.summary
    t_end = s.get("t_end")
    if t_end is None and run.probes is not None:
        t_end = float(run.probes["t"][-1])
    duration = None if t_end is None else float(t_end) - run.t_impact

    def val(key):
        v = s.get(key)
        return None if v is None else float(v)

    e_in, ke_in = val("energy_in_left_boundary"), val("kinetic_energy_flux_in_left_boundary")
    # The exchange between t_impact and the end (older runs only have totals since t = 0).
    def after_impact(key):
        value = val(key + "_after_impact")
        return value if value is not None else val(key)

    heat, drag, pgrad = after_impact("exchange_heat"), after_impact("exchange_drag_work"), \
        after_impact("exchange_pressure_gradient_work")

    def frac(a, b):
        return None if a is None or not b else a / b

    budget = {
        "definitions": {
            "energy_in_left_boundary_J_per_m": "summary.json energy_in_left_boundary: total gas "
                "energy (rho E + p) u integrated over the x_min boundary and time from t_impact to "
                "t_end, J per metre of depth. Depends on the gas model's energy zero "
                "(ThermallyPerfectAir: h = 0 at 298.15 K; CaloricallyPerfectGas: e = 0 at 0 K)",
            "kinetic_energy_in_left_boundary_J_per_m": "summary.json "
                "kinetic_energy_flux_in_left_boundary: mass through x_min since t_impact times "
                "|u_inflow|^2/2, J per metre of depth (reference-free; the paper's 7238 kW/m "
                "is within 0.7 % of the nominal 1/2 rho u^3 H of the post-shock state (not of this measured "
                "inflow), and within 0.15 % of a tenth of the total enthalpy flux rho u (c_p T + "
                "u^2/2) H; docs/validation/shock_curtain.md)",
            "exchange_heat_J_per_m": "summary.json exchange_heat: heat the gas gave to the "
                "particles, sum over parcels of n_z Q dt, from t_impact to t_end (exchange_heat_after_impact), J/m",
            "exchange_drag_work_J_per_m": "summary.json exchange_drag_work_after_impact: sum n_z F_drag . u_p dt"
                " from t_impact (work done on the particles by drag), J/m",
            "exchange_pressure_gradient_work_J_per_m": "summary.json "
                "exchange_pressure_gradient_work_after_impact: sum n_z F_pgrad . u_p dt from t_impact, J/m",
            "fraction_*_of_total": "exchange / energy_in_left_boundary",
            "fraction_*_of_kinetic": "exchange / kinetic energy in (the paper's 12 % read, with "
                                     "DESIGN.md section 4, as heat rate over this rate)",
            "mean_rate_*_W_per_m": "value / (t_end - t_impact)",
            "heat_from_particles_csv_J_per_m": "cross-check: integral over time (t >= t_impact) of "
                "n * n_z * heat_mean from particles.csv (n = parcels, n_z from --nz)",
            "note": "the exchange and the boundary energies both run from t_impact (summary.json's "
                    "*_after_impact keys; runs without them fall back to the exchange totals since "
                    "t = 0, which before impact hold only the still-air drag on the falling curtain)",
        },
        "t_impact_s": run.t_impact, "t_end_s": None if t_end is None else float(t_end),
        "duration_after_impact_s": duration,
        "energy_in_left_boundary_J_per_m": e_in,
        "kinetic_energy_in_left_boundary_J_per_m": ke_in,
        "exchange_heat_J_per_m": heat,
        "exchange_drag_work_J_per_m": drag,
        "exchange_pressure_gradient_work_J_per_m": pgrad,
        "fraction_heat_of_total": frac(heat, e_in),
        "fraction_drag_work_of_total": frac(drag, e_in),
        "fraction_pressure_gradient_work_of_total": frac(pgrad, e_in),
        "fraction_heat_of_kinetic": frac(heat, ke_in),
        "fraction_drag_work_of_kinetic": frac(drag, ke_in),
        "fraction_pressure_gradient_work_of_kinetic": frac(pgrad, ke_in),
        "n_z": nz,
        "paper": {"heat_fraction": 0.12, "incoming_kW_per_m": 7238,
                  "heat_printed_kW_per_m": 895,
                  "heat_2W_x_1447_x_3093_kW_per_m": 2.0 * 1447 * 3093 / 1e3},
    }
    if duration and duration > 0:
        for name, v in [("energy_in_left_boundary", e_in), ("kinetic_energy_in_left_boundary", ke_in),
                        ("exchange_heat", heat), ("exchange_drag_work", drag)]:
            budget[f"mean_rate_{name}_W_per_m"] = None if v is None else v / duration
    parts = run.particles
    budget["heat_from_particles_csv_J_per_m"] = None
    if parts is not None and "heat_mean" in parts:
        sel = parts["t"] >= run.t_impact
        if np.count_nonzero(sel) >= 2:
            budget["heat_from_particles_csv_J_per_m"] = float(
                np.trapz(parts["n"][sel] * nz * parts["heat_mean"][sel], parts["t"][sel]))
    return budget


def print_budget(b):
    def fmt(v, scale=1.0, spec="12.4g"):
        return f"{'n/a':>12}" if v is None else format(v * scale, spec)

    print("energy budget (per metre of depth, t_impact .. t_end):")
    print(f"  {'quantity':44s} {'J/m':>12} {'of total':>12} {'of kinetic':>12}")
    print(f"  {'energy in through x_min (total)':44s} {fmt(b['energy_in_left_boundary_J_per_m'])}")
    print(f"  {'kinetic energy in through x_min':44s} "
          f"{fmt(b['kinetic_energy_in_left_boundary_J_per_m'])}")
    for label, key, fk in [("heat to particles", "exchange_heat_J_per_m", "heat"),
                           ("drag work on particles", "exchange_drag_work_J_per_m", "drag_work"),
                           ("pressure-gradient work on particles",
                            "exchange_pressure_gradient_work_J_per_m", "pressure_gradient_work")]:
        print(f"  {label:44s} {fmt(b[key])} {fmt(b['fraction_' + fk + '_of_total'], 100, '11.2f')}%"
              f" {fmt(b['fraction_' + fk + '_of_kinetic'], 100, '11.2f')}%")
    print(f"  {'heat, cross-check from particles.csv':44s} "
          f"{fmt(b['heat_from_particles_csv_J_per_m'])}")


def print_numbers(v):
    def ms(x):
        return "n/a" if x is None else f"{x * 1e3:.3f} ms"

    def kpa(x):
        return "n/a" if x is None else f"{x / 1e3:.1f} kPa"

    print("validation numbers (t - t_impact):")
    print(f"  P1 incident arrival {ms(v['t_P1_incident_arrival_s'])}, plateau "
          f"{kpa(v['p_P1_incident_plateau_Pa'])} (paper 310 kPa)")
    print(f"  P1 reflected arrival {ms(v['t_P1_reflected_arrival_s'])}, plateau "
          f"{kpa(v['p_P1_reflected_plateau_Pa'])} (paper 650 kPa)")
    print(f"  P2 transmitted arrival {ms(v['t_P2_transmitted_arrival_s'])}, plateau "
          f"{kpa(v['p_P2_transmitted_plateau_Pa'])} (paper 200 kPa)")
    ratio = v["transmitted_to_incident"]
    print(f"  transmitted/incident {'n/a' if ratio is None else f'{ratio:.3f}'} (paper 0.65)")
    print(f"  shock emergence behind the curtain {ms(v['t_shock_emergence_s'])} (paper 0.05 ms)")
    xt = v["p_P2_transmitted_xt_2ms_Pa"]
    print(f"  transmitted on the x-t diagram at 2 ms {kpa(xt)} (paper 200 kPa)")
    print(f"  DPF reaches x(P2) {ms(v['t_dpf_reaches_P2_s'])}, particles at the P2 probe "
          f"{ms(v['t_particles_at_P2_s'])} (paper 8.5 ms)")
    c = v["contact_in_contact_N"]
    if c and c["p99"] is not None:
        print(f"  contact |F_x| of parcels in contact (snapshots to {CONTACT_WINDOW_S * 1e3:g} ms): "
              f"99th percentile {c['p99']:.3g} N, "
              f"largest {c['max']:.3g} N, against a mean |drag| of {c['mean_abs_drag']:.3g} N")


# ---- figures ------------------------------------------------------------------------------------

def save(fig, run, name):
    path = run.dir / name
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"plot_shock_curtain: wrote {path}")


def read_experiment(path):
    rows = {"P1": ([], []), "P2": ([], [])}
    with open(path) as f:
        reader = csv.DictReader(f)
        missing = {"probe", "t_ms", "p_kPa"} - set(reader.fieldnames or [])
        if missing:
            raise RunError(f"{path}: columns {sorted(missing)} missing (need probe,t_ms,p_kPa)")
        for line, r in enumerate(reader, start=2):
            name = (r["probe"] or "").strip()
            if name in rows:
                try:
                    t_ms, p_kpa = float(r["t_ms"]), float(r["p_kPa"])
                except (TypeError, ValueError):
                    raise RunError(f"{path}, line {line}: t_ms and p_kPa must be numbers") from None
                rows[name][0].append(t_ms)
                rows[name][1].append(p_kpa)
    return rows


def fig4_probe_pressure(run, numbers, experiment):
    if run.probes is None:
        return note("probes.csv missing: fig4 skipped")
    exp = read_experiment(experiment) if experiment else None
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    windows = numbers.get("plateau_windows_s", {})
    for ax, name in zip(axes, ["P1", "P2"]):
        key = name + "_p"
        if key not in run.probes:
            ax.text(0.5, 0.5, f"no {name} in probes.csv", transform=ax.transAxes, ha="center")
            continue
        ax.plot(run.rel_ms(run.probes["t"]), run.probes[key] / 1e3, color="C0", lw=1.2,
                label="this run")
        if name == "P1":
            ax.axhline(310, ls="--", color="k", lw=0.9, label="paper: incident 310 kPa")
            ax.axhline(650, ls="--", color="C3", lw=0.9, label="paper: reflected 650 kPa")
            ax.axhline(798, ls=":", color="C3", lw=1.0, label="ideal gas: rigid-wall reflection 798 kPa")
        else:
            ax.axhline(200, ls="--", color="C2", lw=0.9, label="paper: transmitted 200 kPa")
        ax.axhline(308.9, ls=":", color="k", lw=1.0, label="ideal gas RH: incident 308.9 kPa")
        for wname, w in windows.items():
            if wname.startswith(name) and None not in w:
                ax.axvspan(w[0] * 1e3, w[1] * 1e3, color="0.85", zorder=0)
        if exp is not None and exp[name][0]:
            ax.plot(exp[name][0], exp[name][1], "ko", ms=3, label="experiment")
        ax.set_ylabel("p [kPa]")
        ax.set_title(f"{name} (top wall, x = {run.probe_x[name]} m); grey: plateau windows",
                     fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t - t_impact [ms]")
    fig.tight_layout()
    save(fig, run, "fig4_probe_pressure.png")


def fig3_xt_pressure(run):
    if run.row is None:
        return note("row_history.csv missing: fig3 skipped")
    x, t, p = run.row
    stride = max(1, len(t) // 1500)
    fig, ax = plt.subplots(figsize=(8, 6))
    mesh = ax.pcolormesh(x, run.rel_ms(t[::stride]), p[::stride] / 1e3, shading="nearest",
                         cmap="viridis", rasterized=True)
    fig.colorbar(mesh, ax=ax, label="p at the top wall [kPa]")
    if run.particles is not None:
        tp = run.rel_ms(run.particles["t"])
        ax.plot(run.particles["upf"], tp, "w--", lw=1.2, label="UPF")
        ax.plot(run.particles["dpf"], tp, "w-.", lw=1.2, label="DPF")
        legend = ax.legend(loc="upper left", fontsize=8, facecolor="0.35", framealpha=0.8)
        for text in legend.get_texts():
            text.set_color("w")
    else:
        note("particles.csv missing: fig3 drawn without UPF/DPF")
    ts = run.rel_ms(t[::stride])
    ax.set_ylim(ts.min(), ts.max())
    ax.set_xlim(x.min(), x.max())
    for name, xp in run.probe_x.items():
        ax.axvline(xp, color="r", ls=":", lw=1.0)
        ax.text(xp, 1.0, f" {name}", color="r", transform=ax.get_xaxis_transform(), va="bottom")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("t - t_impact [ms]")
    ax.set_title("Pressure along the top wall (x-t diagram)", pad=14)
    fig.tight_layout()
    save(fig, run, "fig3_xt_pressure.png")


def fig5_fronts(run, numbers):
    if run.particles is None:
        return note("particles.csv missing: fig5 skipped")
    tp = run.rel_ms(run.particles["t"])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(tp, run.particles["upf"], label="UPF (smallest parcel x)")
    ax.plot(tp, run.particles["dpf"], label="DPF (largest parcel x)")
    ax.axhline(run.probe_x["P2"], color="r", ls=":", lw=1.0, label=f"P2, x = {run.probe_x['P2']} m")
    ax.axvline(8.5, color="g", ls="--", lw=1.0, label="paper: particles reach P2 at 8.5 ms")
    t2 = numbers.get("t_dpf_reaches_P2_s")
    if t2 is not None:
        ax.plot([t2 * 1e3], [run.probe_x["P2"]], "ko")
        ax.annotate(f"DPF reaches P2: {t2 * 1e3:.2f} ms", (t2 * 1e3, run.probe_x["P2"]),
                    xytext=(-150, 15), textcoords="offset points", fontsize=9,
                    arrowprops=dict(arrowstyle="->"))
    else:
        ax.text(0.02, 0.9, "DPF does not reach P2 in this run", transform=ax.transAxes, fontsize=9)
    ax.set_xlabel("t - t_impact [ms]")
    ax.set_ylabel("x [m]")
    ax.set_title("Upstream and downstream particle fronts")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left")
    fig.tight_layout()
    save(fig, run, "fig5_fronts.png")


def fig6_pressure_snapshots(run):
    chosen = [(k, t) for k, t in run.snapshots if t - run.t_impact > 0.0]
    if not chosen:
        return note("no field snapshots after t_impact: fig6 skipped")
    x_min, x_max, y_min, y_max, nx, ny = run.grid()
    xe = np.linspace(x_min, x_max, nx + 1)
    ye = np.linspace(y_min, y_max, ny + 1)
    xc = 0.5 * (xe[1:] + xe[:-1])
    cols = np.nonzero((xc >= SNAPSHOT_X_RANGE[0]) & (xc <= SNAPSHOT_X_RANGE[1]))[0]
    if len(cols) == 0:
        return note("the grid does not cover x = -0.2..0.8 m: fig6 skipped")
    c0, c1 = cols[0], cols[-1] + 1
    panels = []
    for k, t in chosen:
        p = run.field(k, "p")
        if p is None:
            note(f"fields_{k:04d}.h5 missing: snapshot {k} left out of fig6")
            continue
        if p.shape != (ny, nx):
            raise RunError(f"{run.dir / f'fields_{k:04d}.h5'}: p has shape {p.shape}, "
                           f"summary.json says ny, nx = {ny}, {nx}")
        panels.append((k, t, p[:, c0:c1] / 1e3, run.parcels(k)))
    if not panels:
        return note("no field files found: fig6 skipped")
    vmin = min(float(q.min()) for _, _, q, _ in panels)
    vmax = max(float(q.max()) for _, _, q, _ in panels)
    n = len(panels)
    ncol = 1 if n <= 6 else (2 if n <= 16 else 3)
    nrow = math.ceil(n / ncol)
    aspect = (y_max - y_min) / (SNAPSHOT_X_RANGE[1] - SNAPSHOT_X_RANGE[0])
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.5 * ncol + 1.2, (6.0 * aspect + 0.35) * nrow + 0.9),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    mesh = None
    for ax, (k, t, q, parc) in zip(axes.flat, panels):
        mesh = ax.pcolormesh(xe[c0:c1 + 1], ye, q, vmin=vmin, vmax=vmax, cmap="viridis",
                             shading="flat", rasterized=True)
        if parc is not None:
            ax.plot(parc["x"], parc["y"], "k.", ms=1.0, mew=0)
        ax.set_xlim(SNAPSHOT_X_RANGE)
        ax.set_ylim(y_min, y_max)
        ax.set_aspect("equal")
        ax.text(0.01, 0.78, f"{(t - run.t_impact) * 1e3:.2f} ms", transform=ax.transAxes,
                fontsize=8, color="w", bbox=dict(facecolor="k", alpha=0.4, lw=0))
    for ax in axes[-1]:
        ax.set_xlabel("x [m]")
    for ax in axes[:, 0]:
        ax.set_ylabel("y [m]")
    fig.suptitle("Pressure near the curtain (black dots: parcels); t - t_impact as labelled",
                 fontsize=10)
    fig.colorbar(mesh, ax=axes, label="p [kPa]", shrink=min(1.0, 0.4 + 0.15 * nrow), aspect=30)
    save(fig, run, "fig6_pressure_snapshots.png")


def snapshot_dots(run, column):
    """(t - t_impact [ms], values) of one parcels_NNNN.csv column over all snapshots."""
    ts, vs = [], []
    for k, t in run.snapshots:
        parc = run.parcels(k)
        if parc is not None and column in parc:
            ts.append(np.full(len(parc[column]), (t - run.t_impact) * 1e3))
            vs.append(parc[column])
    if not ts:
        return None, None
    return np.concatenate(ts), np.concatenate(vs)


def per_particle_panels(run, figure, suptitle, colour, legend_loc, specs):
    """Three panels over t - t_impact, one per (particles.csv column, parcels_NNNN.csv column,
    title, y label, the paper's value or None, clip): the mean over all particles as a line, the
    single particles of the snapshots as dots; with clip the axis ends at the 99.5th percentile of
    the single-particle values (contacts have rare spikes)."""
    if run.particles is None:
        return note(f"particles.csv missing: {figure} skipped")
    tp = run.rel_ms(run.particles["t"])
    fig, axes = plt.subplots(len(specs), 1, figsize=(7, 8), sharex=True)
    for ax, (col, dots, title, ylabel, paper, clip) in zip(axes, specs):
        td, vd = snapshot_dots(run, dots)
        if td is not None:
            ax.plot(td, vd, ".", color="0.6", ms=1.5, label="single particles (snapshots)")
        if col in run.particles:
            ax.plot(tp, run.particles[col], color=colour, lw=1.4, label="mean over all particles")
        if paper is not None:
            unit = ylabel.split("[")[1].rstrip("]").replace("-", "")
            ax.axhline(paper, color="k", ls="--", lw=0.8, label=f"paper: about {paper:g} {unit}")
        if clip and td is not None and len(vd):
            lim = float(np.percentile(np.abs(vd), 99.5)) or 1.0
            ax.set_ylim(-1.1 * lim, 1.1 * lim)
            title += " (axis clipped at the 99.5th percentile of |single-particle values|)"
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10, loc="left")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc=legend_loc)
    axes[-1].set_xlabel("t - t_impact [ms]")
    fig.suptitle(suptitle)
    fig.tight_layout()
    save(fig, run, f"{figure}.png")


def fig7_forces(run):
    per_particle_panels(run, "fig7_forces", "Forces per real particle", "C0", "upper right", [
        ("drag_x_mean", "drag_x", "(a) quasi-steady drag", "F_drag,x [N]", 0.01, False),
        ("pgrad_x_mean", "pgrad_x", "(b) pressure-gradient force", "F_pres,x [N]", None, False),
        ("contact_x_mean", "contact_x", "(c) contact force", "F_contact,x [N]", None, True)])


def fig8_heat_re(run):
    per_particle_panels(run, "fig8_heat_re", "Heat transfer per real particle", "C1", "lower right", [
        ("re_mean", "re", "(a) particle Reynolds number", "Re_p [-]", 5e4, False),
        ("T_mean", "T", "(b) particle surface temperature", "T_p [K]", None, False),
        ("heat_mean", "heat", "(c) heat flux from the gas to a particle", "Q [W]", 2.0, False)])


def fig9_vs_height(run):
    after = [(k, t) for k, t in run.snapshots if run.parcels(k) is not None]
    if not after:
        return note("no parcels_NNNN.csv snapshots: fig9 skipped")
    k, t = min(after, key=lambda kt: abs(kt[1] - run.t_impact - 1e-3))
    parc = run.parcels(k)
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    y0 = parc["y0"]
    edges = np.linspace(np.nanmin(y0), np.nanmax(y0) + 1e-12, 21)
    centres = 0.5 * (edges[1:] + edges[:-1])
    for ax, (col, label) in zip(axes, [("drag_x", "(a) quasi-steady drag, x [N]"),
                                       ("pgrad_x", "(b) pressure-gradient force, x [N]"),
                                       ("heat", "(c) heat flux [W]")]):
        v = parc[col]
        ax.plot(y0, v, ".", color="0.55", ms=2, label="single particles")
        which = np.digitize(y0, edges) - 1
        mean = np.array([np.mean(v[which == b]) if np.any(which == b) else np.nan
                         for b in range(len(centres))])
        ax.plot(centres, mean, "o-", color="C3", ms=3, label="binned mean")
        ax.set_xlabel("initial height y0 [m]")
        ax.set_ylabel(label.split(") ")[1])
        ax.set_title(label.split(" [")[0], fontsize=10, loc="left")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Per real particle vs initial height at t - t_impact = "
                 f"{(t - run.t_impact) * 1e3:.2f} ms (snapshot {k})")
    fig.tight_layout()
    save(fig, run, "fig9_vs_height.png")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="plot_shock_curtain.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("results", metavar="RESULTS_DIR")
    ap.add_argument("--experiment", metavar="FILE", help="CSV probe,t_ms,p_kPa drawn on fig4")
    ap.add_argument("--incomplete", action="store_true",
                    help="plot a run that stopped early (summary.json status not 'completed')")
    ap.add_argument("--nz", type=float, default=1447.0,
                    help="real particles per parcel per metre (heat cross-check only)")
    args = ap.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if args.experiment and not Path(args.experiment).is_file():
            raise RunError(f"--experiment {args.experiment}: no such file")
        run = Run(args.results, allow_incomplete=args.incomplete)
        numbers = extract_numbers(run)
        (run.dir / "validation_numbers.json").write_text(json.dumps(numbers, indent=2) + "\n")
        print(f"plot_shock_curtain: wrote {run.dir / 'validation_numbers.json'}")
        budget = energy_budget(run, args.nz)
        (run.dir / "energy_budget.json").write_text(json.dumps(budget, indent=2) + "\n")
        print(f"plot_shock_curtain: wrote {run.dir / 'energy_budget.json'}")
        print_numbers(numbers)
        print_budget(budget)
        if plt is None:
            print("plot_shock_curtain.py: warning: matplotlib is missing (apt install "
                  "python3-matplotlib; scripts/setup.sh does): numbers written, figures skipped",
                  file=sys.stderr)
            return 0
        fig4_probe_pressure(run, numbers, args.experiment)
        fig3_xt_pressure(run)
        fig5_fronts(run, numbers)
        fig6_pressure_snapshots(run)
        fig7_forces(run)
        fig8_heat_re(run)
        fig9_vs_height(run)
    except RunError as err:
        print(f"plot_shock_curtain.py: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
