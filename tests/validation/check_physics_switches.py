#!/usr/bin/python3
"""The physics switches of cases/shock_curtain/in.curtain on the reduced scene
(tests/support/reduced_scene.py), 2 ms after impact: each switch must change what it names, in
the direction its physics says, and leave the budgets closed.

usage: check_physics_switches.py BUILD_DIR"""
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "support"))
import reduced_scene  # noqa: E402

T_END = 2e-3
# Walls' friction on the parcels sliding along the floor and ceiling is an x-force no exchange
# counts (tests/validation/check_reduced_scene.py); no parcel leaves the 0.8 m tube in 2 ms.
FRICTION_TOLERANCE = 0.005


def check(condition, message):
    print(("ok: " if condition else "FAIL: ") + message)
    return condition


def gas_budget_residual(s, quantity):
    """Gas end - start - inflow through the sides - volume terms, over the x_min inflow."""
    inflow = sum(s[f"inflow_{side}_{quantity}"] for side in ("x_min", "x_max", "y_min", "y_max"))
    residual = s[f"gas_{quantity}_end"] - s[f"gas_{quantity}_start"] - inflow - s.get(f"gas_source_{quantity}", 0.0)
    return residual / abs(s[f"inflow_x_min_{quantity}"])


def parcel_momentum_gain(s):
    return s["particle_momentum_x_end"] - s["particle_momentum_x_start"] + s["particle_pending_drag_impulse_x_end"]


def main(build):
    ok = True
    with tempfile.TemporaryDirectory() as root:
        data = reduced_scene.make_curtain(root)

        def run(name, *switches):
            return reduced_scene.run(build, data, os.path.join(root, name), T_END, switches)

        def stderr_of(name, *switches):
            return subprocess.run(reduced_scene.command(build, data, os.path.join(root, name), 1e-5, switches),
                                  capture_output=True, text=True).stderr

        base, base_probes, base_particles = run("base")
        no_heat, _, no_heat_particles = run("heat_off", "dem.variables.heat=off")
        no_pgrad, _, _ = run("pressure_gradient_off", "dem.variables.pressure_gradient=off")
        no_pgrad_alpha, _, _ = run("pressure_gradient_off_alpha_g_feedback_off",
                                   "dem.variables.pressure_gradient=off", "dem.alpha_g_feedback=false")
        no_psi, _, _ = run("volume_fraction_off", "dem.variables.volume_fraction=off")
        no_feedback, _, _ = run("alpha_g_feedback_off", "dem.alpha_g_feedback=false")
        no_feedback_psi, _, _ = run("alpha_g_feedback_off_volume_fraction_off", "dem.alpha_g_feedback=false",
                                    "dem.variables.volume_fraction=off")
        cap_half, _, _ = run("phi_cap_0.5", "dem.variables.phi_cap=0.5")
        clift_gauvin, _, _ = run("clift_gauvin", "dem.variables.drag_law=clift_gauvin")
        schiller_naumann, _, _ = run("schiller_naumann", "dem.variables.drag_law=schiller_naumann")
        contact_runs = {model: run(model, f"dem.variables.contact={model}") for model in ("hertz", "hooke")}

        warnings = {"pgrad off": stderr_of("w1", "dem.variables.pressure_gradient=off"),
                    "base": stderr_of("w2"),
                    "pgrad and alpha_g feedback off": stderr_of("w3", "dem.variables.pressure_gradient=off",
                                                                "dem.alpha_g_feedback=false")}
        bad = subprocess.run(reduced_scene.command(build, data, os.path.join(root, "bad"), T_END,
                                                   ["dem.variables.heat=maybe"]), capture_output=True, text=True)

    drag = base["exchange_drag_impulse_x"]
    ok &= check(bool(np.all(base_particles["n"] == base_particles["n"][0])),
                f"no parcel leaves the tube in {T_END * 1e3:g} ms ({base_particles['n'][0]:.0f} parcels)")
    # heat off: no heat exchanged, no temperature, the gas energy still closes.
    ok &= check(base["exchange_heat"] > 0 and no_heat["exchange_heat"] == 0.0,
                f"heat off: exchanged heat {no_heat['exchange_heat']} J/m (on: {base['exchange_heat']:.4e})")
    ok &= check(bool(np.all(np.isnan(no_heat_particles["T_mean"]))) and
                bool(np.all(np.isfinite(base_particles["T_mean"]))),
                "heat off: particles.csv T_mean is nan (no particle temperature), finite with the heat")
    residual = gas_budget_residual(no_heat, "energy")
    ok &= check(abs(residual) < 1e-10, f"heat off: gas energy budget closes, residual {residual:.1e} of the inflow")

    # pressure gradient off: no such force; the parcels gain exactly the drag's impulse.
    ok &= check(no_pgrad["exchange_pressure_gradient_impulse_x"] == 0.0 and
                no_pgrad["exchange_pressure_gradient_work"] == 0.0 and
                base["exchange_pressure_gradient_impulse_x"] > 0.1 * drag,
                f"pressure gradient off: impulse {no_pgrad['exchange_pressure_gradient_impulse_x']} "
                f"(on: {base['exchange_pressure_gradient_impulse_x']:.4e} N s/m)")
    gain, paid = parcel_momentum_gain(no_pgrad), no_pgrad["exchange_drag_impulse_x"]
    ok &= check(abs(gain - paid) <= FRICTION_TOLERANCE * paid,
                f"pressure gradient off: parcel momentum gain {gain:.5e} = drag impulse {paid:.5e} N s/m "
                f"(within {100 * FRICTION_TOLERANCE} %)")
    warned = {name: "no gas/pressure_gradient fix" in text for name, text in warnings.items()}
    ok &= check(warned == {"pgrad off": True, "base": False, "pgrad and alpha_g feedback off": False},
                f"warned that momentum is not conserved only without the fix and with alpha_g feedback: {warned}")
    recorded = [any("no gas/pressure_gradient fix" in w for w in s["warnings"]) for s in (no_pgrad, base, no_pgrad_alpha)]
    ok &= check(recorded == [True, False, False],
                f"... and summary.json records it (pgrad off, base, pgrad and alpha_g feedback off): {recorded}")
    # The seeded curtain is denser than close packing in a few cells at the start.
    floor = [w for w in base["warnings"] if "alpha_g below the close-packing limit" in w]
    ok &= check(len(floor) == 1 and base["alpha_g_clamped_cell_steps"] > 0,
                f"alpha_g floor warned once and recorded: {floor} ({base['alpha_g_clamped_cell_steps']} cell-steps)")
    # ... and without alpha_g in the gas equations the gas pays that impulse: momentum closes.
    gain, source = parcel_momentum_gain(no_pgrad_alpha), no_pgrad_alpha["gas_source_momentum_x"]
    ok &= check(abs(gain + source) <= FRICTION_TOLERANCE * gain,
                f"pressure gradient and alpha_g feedback off: parcels gain {gain:.5e}, gas source {source:.5e} N s/m")
    residual = gas_budget_residual(no_pgrad_alpha, "momentum_x")
    ok &= check(abs(residual) < 1e-10, f"... gas x-momentum budget closes, residual {residual:.1e} of the inflow")

    # Drag laws and the volume-fraction factor: Psi >= 1 and grows with the cap where the curtain
    # is denser than the cap; Parmar's compressibility correction raises Phi above its M -> 0
    # limit at these Re (1e4) and M (< 0.8); Schiller-Naumann, taken beyond its range (Re < 1e3),
    # keeps falling where Clift-Gauvin's C_D rises again (0.20 against 0.42 at Re = 1e4). The
    # bounds leave the contact-order spread (below 4e-4, the contact models below) far behind.
    for name, s, low, high in (("volume_fraction off", no_psi, 0.5, 0.9),
                               ("phi_cap 0.5", cap_half, 1.001, 1.5),
                               ("clift_gauvin", clift_gauvin, 0.98, 0.998),
                               ("schiller_naumann", schiller_naumann, 0.6, 0.9)):
        ratio = s["exchange_drag_impulse_x"] / drag
        ok &= check(low < ratio < high, f"{name}: drag impulse {ratio:.4f} x that of ling with Psi "
                                        f"(expected in ({low}, {high}))")
    # Without alpha_g in the gas the parcels' models still see their volume fraction (it once fell
    # back to alpha_g = 1 with the gas's, and Psi = 1 made volume_fraction on and off identical).
    ratio = no_feedback_psi["exchange_drag_impulse_x"] / no_feedback["exchange_drag_impulse_x"]
    ok &= check(0.5 < ratio < 0.9, f"alpha_g feedback off: volume_fraction off gives {ratio:.4f} x the drag "
                                   f"impulse of Psi on (expected in (0.5, 0.9), as with feedback)")

    # Contact models: in 2 ms of this dilute curtain the contacts hardly touch the gas or the drag,
    # but they are LIGGGHTS' other models (the runs differ, from each other too).
    def late_p2(s, probes):
        return np.median(probes["P2_p"][probes["t"] - s["t_impact"] > 1.5e-3])

    p2 = late_p2(base, base_probes)
    for model, (s, probes, particles) in contact_runs.items():
        p2_model = late_p2(s, probes)
        ratio = s["exchange_drag_impulse_x"] / drag
        ok &= check(abs(p2_model / p2 - 1) < 1e-3 and abs(ratio - 1) < 2e-3,
                    f"contact {model}: P2 pressure {p2_model / p2 - 1:+.1e}, drag impulse {ratio - 1:+.1e} "
                    f"relative to hooke/stiffness (within 1e-3, 2e-3)")
    u_mean = [base_particles["u_mean"]] + [particles["u_mean"] for _, _, particles in contact_runs.values()]
    distinct = all(not np.array_equal(u, w) for i, u in enumerate(u_mean) for w in u_mean[i + 1:])
    ok &= check(distinct, "hooke/stiffness, hertz and hooke move the parcels differently (mean velocity)")

    message = bad.stderr.strip().splitlines()
    ok &= check(bad.returncode == 1 and "heat_maybe" in bad.stderr,
                f"heat = maybe: exit {bad.returncode}, {' | '.join(message[:2])}")
    return ok


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(0 if main(sys.argv[1]) else 1)
