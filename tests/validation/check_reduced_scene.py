#!/usr/bin/python3
"""The reduced shock / particle-curtain scene (tests/support/reduced_scene.py), 2 ms after
impact, and the physics it must show.

usage: check_reduced_scene.py BUILD_DIR"""
import datetime
import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "support"))
import reduced_scene  # noqa: E402
from reduced_scene import NZ, P_AMBIENT, T_PARTICLES  # noqa: E402


def check(condition, message):
    print(("ok: " if condition else "FAIL: ") + message)
    return condition


def arrival(t, p, threshold, after=-math.inf):
    later = np.nonzero((p > threshold) & (t > after))[0]
    return t[later[0]] if len(later) else math.inf


def main(build):
    with tempfile.TemporaryDirectory() as out:
        data = reduced_scene.make_curtain(out)
        s, probes, particles = reduced_scene.run(build, data, out, 2e-3)

    # Rankine-Hugoniot for thermally perfect air (cfd/shock_relations.hpp, docs/gas_models.md).
    p_incident_rh, p_rigid_wall = 309264.0, 799018.5
    t, ok = probes["t"] - s["t_impact"], True
    t_p1 = arrival(t, probes["P1_p"], 1.2 * P_AMBIENT)
    plateau = np.median(probes["P1_p"][(t > t_p1 + 1e-4) & (t < t_p1 + 4e-4)])
    ok &= check(abs(plateau / p_incident_rh - 1) < 0.02,
                f"incident plateau at P1 {plateau / 1e3:.1f} kPa, RH {p_incident_rh / 1e3:.1f} kPa (2 %)")
    t_reflected = arrival(t, probes["P1_p"], 1.2 * plateau, after=t_p1 + 1e-4)
    reflected = np.median(probes["P1_p"][(t >= t_reflected) & (t < t_reflected + 2e-4)])
    ok &= check(plateau < reflected < p_rigid_wall,
                f"reflected {reflected / 1e3:.1f} kPa between incident and rigid wall {p_rigid_wall / 1e3:.0f} kPa")
    # The curtain's loading sets the reflected and transmitted pressures: this scene gives 674 and
    # 183 kPa (13 Dec 2026; the paper 650 and 200 kPa). Halving n_z gives 578 / 242 kPa, doubling
    # it 736 / 138, leaving the parcels' volume out of the gas 638 / 203: the 5 % bands catch
    # each (the last by its transmitted pressure, +11 %).
    ok &= check(abs(reflected / 674e3 - 1) < 0.05, f"reflected {reflected / 1e3:.1f} kPa within 5 % of 674 kPa")
    t_p2 = arrival(t, probes["P2_p"], 1.2 * P_AMBIENT)
    transmitted = np.median(probes["P2_p"][(t >= t_p2) & (t < t_p2 + 2e-4)])
    ok &= check(P_AMBIENT < transmitted < plateau,
                f"transmitted {transmitted / 1e3:.1f} kPa below the incident {plateau / 1e3:.1f} kPa")
    ok &= check(abs(transmitted / 183e3 - 1) < 0.05, f"transmitted {transmitted / 1e3:.1f} kPa within 5 % of 183 kPa")
    t_bottom = arrival(t, probes["bottom_p"], 1.2 * P_AMBIENT)
    t_top = arrival(t, probes["top_p"], 1.2 * P_AMBIENT)
    ok &= check(t_bottom < t_top, f"transmitted front at x = 0.1 m: bottom wall {t_bottom * 1e3:.4f} ms, "
                                  f"top wall {t_top * 1e3:.4f} ms (curved, strongest where alpha_p is least)")
    du, dd = particles["upf"][-1] - particles["upf"][0], particles["dpf"][-1] - particles["dpf"][0]
    ok &= check(0 < du < dd, f"curtain moves downstream and widens: UPF +{du * 1e3:.2f} mm, DPF +{dd * 1e3:.2f} mm")

    # Budgets. Gas: end - start = inflow through the sides + volume terms, to round-off.
    for quantity, scale in (("mass", s["inflow_x_min_mass"]), ("momentum_x", s["inflow_x_min_momentum_x"]),
                            ("energy", s["inflow_x_min_energy"])):
        inflow = sum(s[f"inflow_{side}_{quantity}"] for side in ("x_min", "x_max", "y_min", "y_max"))
        source = s.get(f"gas_source_{quantity}", 0.0)
        residual = s[f"gas_{quantity}_end"] - s[f"gas_{quantity}_start"] - inflow - source
        ok &= check(abs(residual) <= 1e-10 * abs(scale), f"gas {quantity} budget closes: residual {residual:.2e} "
                                                           f"of {abs(scale):.3e} through x_min")
    # Parcels can leave only through the outflow (the floor and ceiling are walls for them too) and
    # would take what they gained with them: the parcel-side checks allow twice the fraction lost.
    # The momentum check allows 0.5 % more for the walls' friction on the parcels sliding along
    # them, which no exchange counts.
    lost = 1.0 - particles["n"][-1] / particles["n"][0]
    tolerance = 0.005 + 2.0 * lost
    print(f"parcels lost: {100 * lost:.2f} %")
    # Gas + parcels, x-momentum: the parcels' gain is the drag and pressure-gradient impulses;
    # the gas pays the drag exactly and the pressure-gradient force through alpha_g grad p, which
    # matches it only to discretisation level (p grad alpha_p and alpha_p grad p on the grid).
    gained = s["particle_momentum_x_end"] - s["particle_momentum_x_start"]
    paid = s["exchange_drag_impulse_x"] + s["exchange_pressure_gradient_impulse_x"]
    ok &= check(abs(gained + s["particle_pending_drag_impulse_x_end"] - paid) <= tolerance * paid,
                f"parcel momentum gain {gained:.4e} = drag + pressure-gradient impulses {paid:.4e} "
                f"(within {100 * tolerance:.1f} %)")
    reaction = -(s["gas_source_momentum_x"] + s["exchange_drag_impulse_x"])  # alpha_g grad p part
    ok &= check(abs(reaction - s["exchange_pressure_gradient_impulse_x"]) <= 0.1 * abs(s["exchange_pressure_gradient_impulse_x"]),
                f"gas-side reaction of the pressure force {reaction:.4e} vs the parcels' {s['exchange_pressure_gradient_impulse_x']:.4e} (10 %)")
    # Energy: the parcels' heat gain is the deposited heat (the gas lost exactly that, above), to
    # the 10 digits of particles.csv while no parcel is lost.
    m, cp = 2460 * 4 / 3 * math.pi * 0.00045**3, 840.0
    n = particles["n"]
    thermal = NZ * m * cp * (n[-1] * (particles["T_mean"][-1] - T_PARTICLES))
    heat_tolerance = 1e-8 + 2.0 * lost
    ok &= check(abs(thermal - s["exchange_heat"]) <= heat_tolerance * s["exchange_heat"],
                f"parcel heat content gain {thermal:.6e} J/m vs heat exchanged {s['exchange_heat']:.6e} J/m "
                f"(within {heat_tolerance:.1e} of it)")
    started = datetime.datetime.strptime(s["started_utc"], "%Y-%m-%dT%H:%M:%SZ")
    ok &= check(abs(datetime.datetime.utcnow() - started) < datetime.timedelta(hours=1),
                f"summary.json records when the run started ({s['started_utc']} UTC)")
    print(f"reduced scene: {s['wall_seconds']:.1f} s wall, {s['cfd_steps']} gas steps, {s['dem_steps']} DEM steps"
          f" (started {s['started_utc']}, load {s.get('load_average_1min_at_start', 'unknown')})")
    return ok


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(0 if main(sys.argv[1]) else 1)
