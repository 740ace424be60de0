#!/usr/bin/python3
"""Coupled cfddem runs of tests/coupling/cases/box.toml, each checking one property of the
coupling. usage: check_coupled_runs.py BUILD_DIR CHECK   (CHECK: see CHECKS below)

Every check prints what it measured and exits non-zero on failure."""
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "support"))
from cfddem_outputs import read_csv as csv, read_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BOX = os.path.join(HERE, "cases", "box.toml")
SMALL = os.path.abspath(os.path.join(HERE, "..", "..", "cases", "coupled_small", "coupled_small.toml"))
SCENE = os.path.abspath(os.path.join(HERE, "..", "..", "cases", "shock_curtain", "shock_curtain.toml"))
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]


# Settings every run of the current check adds (sample_on_update sets it).
COMMON_SETTINGS = []


def run(build, out, *settings, ranks=1, case=BOX, expect_exit=0):
    command = [os.path.join(build, "cfddem"), case, "--out", out]
    for setting in COMMON_SETTINGS + list(settings):
        command += ["--set", setting]
    if ranks == 2:
        command = MPIRUN + command
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != expect_exit:
        sys.exit(f"FAIL: {' '.join(command)} exited {result.returncode}, expected {expect_exit}\n"
                 f"{result.stdout}\n{result.stderr}")
    return result


summary = read_summary


def check(condition, message):
    print(("ok: " if condition else "FAIL: ") + message)
    if not condition:
        sys.exit(1)


def momentum_balance(s, axis):
    """Gas + parcel momentum + the drag impulse Verlet has not yet applied (start, end)."""
    def total(when):
        return (s[f"gas_momentum_{axis}_{when}"] + s[f"particle_momentum_{axis}_{when}"]
                + s[f"particle_pending_drag_impulse_{axis}_{when}"])
    return total("start"), total("end")


def check_pressure_gradient_work_closes(s, where, bound=1e-3):
    """The gas energy source + heat + drag and pressure-gradient work: -p d(alpha_g)/dt standing in
    for the pressure-gradient work, which is not deposited."""
    work = s["exchange_pressure_gradient_work"]
    energy = s["gas_source_energy"] + s["exchange_heat"] + s["exchange_drag_work"] + work
    check(abs(work) > 0.0 and abs(energy) <= bound * abs(work),
          f"{where}: gas energy source + heat + drag and pressure-gradient work {energy:.3e} J/m "
          f"= {abs(energy) / abs(work):.1e} of the pressure-gradient work (bound {bound:g})")


# ---- the checks ---------------------------------------------------------------------------

def drag_momentum_exact(build, out):
    """Drag-only exchange, alpha_g feedback off: gas + parcels momentum conserved to round-off."""
    run(build, out, "dem.alpha_g_feedback=false", "initial.state.v=-30.0")
    s = summary(out)
    for axis in "xy":
        start, end = momentum_balance(s, axis)
        transferred = abs(s[f"exchange_drag_impulse_{axis}"])
        check(transferred > 1e-3 * abs(start), f"{axis}: drag moved {transferred:.4e} N s/m")
        check(abs(end - start) <= 1e-10 * transferred,
              f"{axis}: momentum change {end - start:.3e} vs exchanged {transferred:.3e}")


def momentum_exact_across_periodic_sides(build, out):
    """Parcels moving at (50, -40) m/s cross the periodic sides in x and y, on 1 and 2 ranks:
    LIGGGHTS wraps them back only when it re-neighbours, so at the end of some sub-cycles parcels
    stand up to half the skin beyond a side. They are deposited there, into the ghosts folded
    across the side (they used to be left out, which broke the balance by 6.5e-4 of the
    exchange), so gas + parcel momentum is still conserved to round-off. With alpha_g feedback
    (the parcels' alpha_g in the gas, from the same deposits), 1 and 2 ranks agree."""
    for ranks in (1, 2):
        where = os.path.join(out, f"np{ranks}")
        run(build, where, "dem.alpha_g_feedback=false", "initial.state.v=-30.0",
            "dem.variables.vx0=50.0", "dem.variables.vy0=-40.0", ranks=ranks)
        s = summary(where)
        for axis in "xy":
            start, end = momentum_balance(s, axis)
            transferred = abs(s[f"exchange_drag_impulse_{axis}"])
            check(abs(end - start) <= 1e-10 * transferred,
                  f"{ranks} rank(s), {axis}: momentum change {end - start:.3e} vs exchanged "
                  f"{transferred:.3e}")
    compare_ranks(build, os.path.join(out, "feedback"),
                  ["initial.state.v=-20.0", "dem.variables.vx0=50.0", "dem.variables.vy0=-40.0"], 1e-11)


def pressure_gradient_momentum_exact(build, out):
    """A shock through the small curtain with alpha_g feedback off (alpha_g = 1): the gas gives
    up the pressure-gradient impulse too (with feedback, the alpha_g grad p term is its
    reaction), so gas + parcels + what entered through the sides close to round-off in x. It did
    not: the imbalance was the whole pressure-gradient impulse. Its work likewise goes into the gas
    energy source."""
    run(build, out, "dem.alpha_g_feedback=false", case=SMALL)
    s = summary(out)
    change = lambda key: s[key + "_end"] - s[key + "_start"]
    inflow = sum(v for k, v in s.items() if k.startswith("inflow_") and k.endswith("_momentum_x"))
    residual = (change("gas_momentum_x") + change("particle_momentum_x")
                + change("particle_pending_drag_impulse_x")
                + change("particle_pending_pressure_gradient_impulse_x") - inflow)
    pgrad = abs(s["exchange_pressure_gradient_impulse_x"])
    exchanged = abs(s["exchange_drag_impulse_x"]) + pgrad
    check(pgrad > 0.1 * exchanged, f"pressure-gradient impulse {pgrad:.4e} N s/m")
    check(abs(residual) <= 1e-10 * exchanged,
          f"x-momentum residual {residual:.3e} N s/m of {exchanged:.4e} exchanged")
    # The same for energy: without alpha_g there is no -p d(alpha_g)/dt to stand in for the
    # pressure-gradient work, so the gas energy source must be minus heat + drag work + that work.
    # Measured 1.3e-14 of the pressure-gradient work (round-off of the sums); a deposit without it
    # misses all of it (2 % of the source).
    work = s["exchange_pressure_gradient_work"]
    energy = s["gas_source_energy"] + s["exchange_heat"] + s["exchange_drag_work"] + work
    check(abs(work) > 0.0 and abs(energy) <= 1e-10 * abs(work),
          f"gas energy source + heat + drag and pressure-gradient work {energy:.3e} J/m "
          f"= {abs(energy) / abs(work):.1e} of the pressure-gradient work (bound 1e-10)")


def drag_momentum_with_alpha(build, out):
    """With alpha_g feedback the alpha_g grad p term is non-conservative: bounded imbalance. In
    the periodic box at near-uniform p it hardly acts; through the small curtain, with the
    pressure-gradient force, it must stand in for that force's reaction (measured 3.3 % of the
    exchange: alpha_g jumps at the curtain's edges) and the gas energy for its work through
    -p d(alpha_g)/dt (measured 8e-5 of it)."""
    run(build, out)
    s = summary(out)
    start, end = momentum_balance(s, "x")
    transferred = abs(s["exchange_drag_impulse_x"])
    check(abs(end - start) <= 2e-3 * transferred,
          f"momentum imbalance {abs(end - start) / transferred:.2e} of the exchange (bound 2e-3)")
    curtain = os.path.join(out, "curtain")
    run(build, curtain, case=SMALL)
    s = summary(curtain)
    change = lambda key: s[key + "_end"] - s[key + "_start"]
    inflow = sum(v for k, v in s.items() if k.startswith("inflow_") and k.endswith("_momentum_x"))
    residual = (change("gas_momentum_x") + change("particle_momentum_x")
                + change("particle_pending_drag_impulse_x")
                + change("particle_pending_pressure_gradient_impulse_x") - inflow)
    exchanged = abs(s["exchange_drag_impulse_x"]) + abs(s["exchange_pressure_gradient_impulse_x"])
    check(abs(residual) <= 0.05 * exchanged,
          f"curtain: x-momentum residual {residual / exchanged:.2e} of the exchange (bound 5e-2)")
    check_pressure_gradient_work_closes(s, "curtain")


def interphase_pressure_impulse(s, axis):
    """What the gas loses through its alpha_g grad p term (its momentum source less the drag
    deposit) and what the parcels received from gas/pressure_gradient."""
    return (-(s[f"gas_source_momentum_{axis}"] + s[f"exchange_drag_impulse_{axis}"]),
            s[f"exchange_pressure_gradient_impulse_{axis}"])


def pressure_gradient_momentum_central(build, out):
    """With alpha_g feedback and dem.grad_p = central the parcels' pressure-gradient impulse is the
    reaction of the gas's alpha_g grad p term (face alpha_g the mean of its two cells): in a
    periodic box of 2 mm cells, a parcel every 5 mm in a 100 m/s stream, they agree to the time
    stepping (measured 2.5e-4). With the default `interpolant` they do not (72 % apart), and the
    curtain's energy closes instead (drag_momentum_with_alpha); through the small curtain
    `central` closes the momentum to 1e-3 of the exchange."""
    box = ["grid.nx=20", "grid.ny=10", "dem.variables.spacing=0.005", "dem.variables.pgrad=1",
           "time.t_end=2e-3", "dem.grad_p=central"]
    run(build, out, *box)
    gas, parcels = interphase_pressure_impulse(summary(out), "x")
    check(abs(parcels) > 1e-4, f"pressure-gradient impulse {parcels:.4e} N s/m")
    check(abs(gas - parcels) <= 1e-3 * abs(parcels),
          f"gas alpha_g grad p {gas:.6e} vs parcels {parcels:.6e} N s/m: "
          f"{abs(gas - parcels) / abs(parcels):.1e} apart (bound 1e-3)")
    curtain = os.path.join(out, "curtain")
    run(build, curtain, "dem.grad_p=central", case=SMALL)
    s = summary(curtain)
    gas, parcels = interphase_pressure_impulse(s, "x")
    exchanged = abs(s["exchange_drag_impulse_x"]) + abs(parcels)
    check(abs(gas - parcels) <= 3e-3 * exchanged,
          f"curtain: gas alpha_g grad p {gas:.4e} vs parcels {parcels:.4e} N s/m: "
          f"{abs(gas - parcels) / exchanged:.1e} of the exchange (bound 3e-3)")


def gas_loss_beyond_exchange(s, axis):
    """What the gas's momentum sources removed beyond the drag and pressure-gradient impulses the
    parcels received (walls and gravity act on the parcels alone, so this is the measure of the
    coupling, not gas + parcel momentum)."""
    return -s[f"gas_source_momentum_{axis}"] - (s[f"exchange_drag_impulse_{axis}"]
                                                + s[f"exchange_pressure_gradient_impulse_{axis}"])


def pressure_gradient_deposited(build, out):
    """dem.pressure_gradient_reaction = deposited: the parcels' pressure-gradient force deposited
    like the drag, and the share phi grad p of the gas's alpha_g grad p term taken back out face by
    face, so that momentum and (through -p d(alpha_g)/dt, with the interpolant's grad p) energy
    both close to the time stepping: in the periodic box of pressure_gradient_momentum_central
    (measured 6e-5 of the pressure-gradient impulse, 1e-4 of its work) and through the small
    curtain (1e-3 of the x exchange, 6e-5 of the work)."""
    box = ["grid.nx=20", "grid.ny=10", "dem.variables.spacing=0.005", "dem.variables.pgrad=1",
           "time.t_end=2e-3", "dem.pressure_gradient_reaction=deposited"]
    run(build, out, *box)
    s = summary(out)
    for axis in "xy":
        missing = gas_loss_beyond_exchange(s, axis)
        pgrad = abs(s[f"exchange_pressure_gradient_impulse_{axis}"])
        check(abs(missing) <= 1e-3 * pgrad,
              f"box, {axis}: the gas lost {missing:.3e} N s/m beyond the exchange, "
              f"{abs(missing) / pgrad:.1e} of the pressure-gradient impulse (bound 1e-3)")
    check_pressure_gradient_work_closes(s, "box")
    # Without the pressure-gradient fix the share taken out leaves the gas feeling grad p whole:
    # momentum closes (measured 2e-6 of the drag exchange, against 4.2e-4 with the alpha_g term)
    # and the run is not warned about the missing fix.
    bare = os.path.join(out, "no_pressure_gradient_fix")
    result = run(build, bare, "dem.pressure_gradient_reaction=deposited")
    s = summary(bare)
    start, end = momentum_balance(s, "x")
    drag = abs(s["exchange_drag_impulse_x"])
    check(abs(end - start) <= 2e-5 * drag,
          f"box without gas/pressure_gradient: momentum change {abs(end - start) / drag:.1e} of the "
          f"drag exchange (bound 2e-5)")
    check("no gas/pressure_gradient fix" not in result.stderr,
          "box without gas/pressure_gradient: no warning of a missing share")
    curtain = os.path.join(out, "curtain")
    run(build, curtain, "dem.pressure_gradient_reaction=deposited", case=SMALL)
    s = summary(curtain)
    missing = gas_loss_beyond_exchange(s, "x")
    exchanged = abs(s["exchange_drag_impulse_x"]) + abs(s["exchange_pressure_gradient_impulse_x"])
    check(abs(missing) <= 3e-3 * exchanged,
          f"curtain: the gas lost {missing:.3e} N s/m beyond the exchange, "
          f"{abs(missing) / exchanged:.1e} of it (bound 3e-3)")
    check_pressure_gradient_work_closes(s, "curtain")


def heat_exact(build, out):
    """Heat only (gas and parcels at rest): the gas loses exactly the heat the parcels got."""
    run(build, out, "initial.state.u=0.0", "initial.state.T=400.0", "dem.variables.heat=1")
    s = summary(out)
    heat = s["exchange_heat"]
    lost = s["gas_energy_start"] - s["gas_energy_end"]
    check(heat > 0.0, f"heat to parcels {heat:.6e} J/m")
    # Round-off: the cell updates and the sum over cells of ~1e2 J/m of gas energy.
    check(abs(lost - heat) <= 1e-12 * abs(s["gas_energy_start"]),
          f"gas energy lost {lost:.10e} vs heat {heat:.10e} (gas holds {s['gas_energy_start']:.3e})")
    particles = csv(os.path.join(out, "particles.csv"))
    n, nz, m, cp = s["parcels"], 1447.0, 2460 * 4 / 3 * math.pi * 0.00045**3, 840.0
    gained = n * nz * m * cp * (particles["T_mean"][-1] - particles["T_mean"][0])
    check(abs(gained - heat) <= 1e-3 * heat,
          f"parcel thermal energy gained {gained:.6e} vs heat {heat:.6e} (rel {abs(gained - heat) / heat:.1e})")


def energy_total(build, out):
    """Drag and heat in a moving gas: gas + parcel kinetic + parcel thermal energy conserved to
    the time-discretisation level of the drag work (Verlet vs the sampled F . u_p)."""
    run(build, out, "dem.variables.heat=1", "dem.alpha_g_feedback=false")
    s = summary(out)
    particles = csv(os.path.join(out, "particles.csv"))
    n, nz, m, cp = s["parcels"], 1447.0, 2460 * 4 / 3 * math.pi * 0.00045**3, 840.0
    thermal = n * nz * m * cp * (particles["T_mean"][-1] - particles["T_mean"][0])
    change = ((s["gas_energy_end"] - s["gas_energy_start"])
              + (s["particle_kinetic_energy_end"] - s["particle_kinetic_energy_start"]) + thermal)
    exchanged = s["exchange_heat"] + abs(s["exchange_drag_work"])
    lost = s["gas_energy_start"] - s["gas_energy_end"]
    check(abs(lost - s["exchange_heat"] - s["exchange_drag_work"]) <= 1e-12 * abs(s["gas_energy_start"]),
          f"gas loses exactly the deposited heat + drag work ({lost:.10e} J/m)")
    check(abs(change) <= 1e-3 * exchanged,
          f"total energy change {change:.3e} J/m of {exchanged:.3e} exchanged (bound 1e-3)")


def static_bed(build, out):
    """A dense parcel bed at rest in still gas stays at rest: no flow from the alpha_g field."""
    run(build, out, "initial.state.u=0.0", "dem.variables.spacing=0.001", "dem.variables.law=ling",
        "dem.variables.phi_cap=0.3", "dem.variables.pgrad=1", "dem.variables.heat=1",
        "dem.variables.T0=300.0", "time.t_end=1e-4", "output.field_interval=5e-5")
    with h5py.File(os.path.join(out, "fields_0002.h5")) as f:
        u, v, alpha, p = (np.array(f[k]) for k in ("u", "v", "alpha_g", "p"))
    check(alpha.min() < 0.7, f"the bed fills the box: alpha_g from {alpha.min():.3f} to {alpha.max():.3f}")
    check(np.abs(u).max() < 1e-9 and np.abs(v).max() < 1e-9,
          f"gas speed stays {max(np.abs(u).max(), np.abs(v).max()):.2e} m/s")
    check(np.ptp(p) <= 1e-9 * p.mean(), f"pressure uniform to {np.ptp(p) / p.mean():.1e}")
    parcels = csv(os.path.join(out, "parcels_0002.csv"))
    speed = np.hypot(parcels["vx"], parcels["vy"]).max()
    check(speed < 1e-9, f"parcel speed stays {speed:.2e} m/s")


def air_viscosity(T):
    """Gordon-McBride fits with Wilke mixing (DESIGN.md) for the reference ODE."""
    fits = {"N2": (0.62526577, -31.779652, -1640.7983, 1.7454992, 28.0134e-3),
            "O2": (0.60916180, -52.244847, -599.74009, 2.0410801, 31.9988e-3)}
    x = {"O2": 1 / 4.76, "N2": 3.76 / 4.76}
    mu = {k: 1e-7 * math.exp(a * math.log(T) + b / T + c / T**2 + d) for k, (a, b, c, d, _) in fits.items()}
    M = {k: v[4] for k, v in fits.items()}
    total = 0.0
    for i in mu:
        denominator = sum(x[j] * (1 + (mu[i] / mu[j]) ** 0.5 * (M[j] / M[i]) ** 0.25) ** 2
                          / math.sqrt(8 * (1 + M[i] / M[j])) for j in mu)
        total += x[i] * mu[i] / denominator
    return total


def dilute_cloud_ode(build, out):
    """n_z -> 0: the gas is undisturbed and the parcels follow the single-particle ODE of
    Schiller-Naumann drag in the uniform stream (RK4 with a small step as the reference)."""
    run(build, out, "dem.variables.nz=1e-3", "time.t_end=5e-3", "dem.particle_interval=1e-4")
    particles = csv(os.path.join(out, "particles.csv"))
    probes = csv(os.path.join(out, "probes.csv"))
    # What the gas may lose is the momentum the (1e-3 real particles per) parcels gained.
    s = summary(out)
    share = s["particle_momentum_x_end"] / s["gas_momentum_x_start"]
    change = np.abs(probes["a_u"] / 100.0 - 1.0).max()
    check(share < 1e-5 and change < 1.5 * share,
          f"gas velocity undisturbed to {change:.1e} (parcels took {share:.1e} of its momentum)")
    # ... and what it lost is what they gained (a bound on the change alone passed without any
    # deposit at all), up to the non-conservative alpha_g grad p term (measured 1.4e-3 of it).
    start, end = momentum_balance(s, "x")
    gained = s["particle_momentum_x_end"] - s["particle_momentum_x_start"]
    check(abs(end - start) <= 1e-2 * gained,
          f"gas + parcel momentum change {end - start:.2e} N s/m against the parcels' gain {gained:.2e}")
    rho, U, d, m = 1.0e5 / (287.05 * 300.0), 100.0, 0.0009, 2460 * 4 / 3 * math.pi * 0.00045**3
    mu = air_viscosity(300.0)

    def acceleration(vp):
        re = rho * abs(U - vp) * d / mu
        return 3 * math.pi * mu * d * (U - vp) * (1 + 0.15 * re**0.687) / m

    t, vp, h, worst = 0.0, 0.0, 1e-8, 0.0
    for t_end, u_run in zip(particles["t"], particles["u_mean"]):
        while t < t_end - 1e-15:
            step = min(h, t_end - t)
            k1 = acceleration(vp)
            k2 = acceleration(vp + 0.5 * step * k1)
            k3 = acceleration(vp + 0.5 * step * k2)
            k4 = acceleration(vp + step * k3)
            vp += step * (k1 + 2 * k2 + 2 * k3 + k4) / 6
            t += step
        if vp > 0:
            worst = max(worst, abs(u_run - vp) / vp)
    check(vp > 3.0, f"parcels accelerated to {vp:.4f} m/s in 5 ms")
    # Tolerance: the drag coefficient is refreshed from the gas at intervals and velocity Verlet
    # is second order in dt_dem = 2e-7 s against tau ~ 0.1 s; both give well under 1e-3.
    check(worst < 1e-3, f"parcel velocity vs ODE: worst relative difference {worst:.2e}")


def substeps_within_cfl(build, out):
    """Each gas step is N whole DEM steps, N = floor(dt_CFL / dt_DEM): never longer than the CFL
    step (rounding N up would take the gas past its stability limit by up to a DEM step, which
    no budget notices) and no shorter than it need be. A dilute cloud (n_z = 1e-3) leaves the box's
    gas uniform: dt_CFL = cfl / ((|u| + a)/dx + (|v| + a)/dy) = 2.52e-6 s = 12.6 DEM steps, N = 12
    (only the step that meets t_end may take fewer)."""
    run(build, out, "dem.variables.nz=1e-3", "time.t_end=1e-4")
    s = summary(out)
    a = math.sqrt(1.4 * 287.05 * 300.0)
    dt_cfl = 0.5 / ((100.0 + a) / 0.004 + a / 0.004)
    n = math.floor(dt_cfl / s["dem_time_step"])
    gas, dem = s["cfd_steps"], s["dem_steps"]
    check(n == 12 and (n - 1) * gas < dem <= n * gas,
          f"{dem} DEM steps in {gas} gas steps: {dem / gas:.3f} per gas step, at most "
          f"floor(dt_CFL / dt_DEM) = floor({dt_cfl / s['dem_time_step']:.3f}) = {n}")
    check(abs(dem * s["dem_time_step"] - s["t_end"]) <= 1e-12 * s["t_end"],
          f"gas and DEM clocks agree at t = {s['t_end']:.6e} s")


def compare_ranks(build, out, case_settings, tolerance, case=BOX):
    one, two = os.path.join(out, "np1"), os.path.join(out, "np2")
    run(build, one, *case_settings, case=case)
    run(build, two, *case_settings, ranks=2, case=case)
    a, b = csv(os.path.join(one, "probes.csv")), csv(os.path.join(two, "probes.csv"))
    worst = max(np.abs(a[k] - b[k]).max() / max(np.abs(a[k]).max(), 1e-300) for k in a if k != "t")
    check(len(a["t"]) == len(b["t"]), f"{len(a['t'])} probe lines on both")
    check(worst <= tolerance, f"probes 1 vs 2 ranks: worst relative difference {worst:.2e} (bound {tolerance:g})")


def ranks_dilute(build, out):
    """No collisions: 1 and 2 ranks agree as closely as uneven slabs do (measured: identical)."""
    compare_ranks(build, out, ["initial.state.v=-20.0"], 1e-11)


def ranks_uneven_slabs(build, out):
    """Uneven slabs (parallel.x_cuts, shared by the gas and LIGGGHTS): still the 1-rank result.
    Bound 1e-11: fused multiply-adds may round differently in a differently split loop."""
    compare_ranks(build, out, ["initial.state.v=-20.0", "parallel.x_cuts=[0.012]"], 1e-11)


def ranks_colliding(build, out):
    """A shock through a colliding curtain: the contact sums may run in another order on two
    ranks; measured, the probes agree to the bit but for a column near zero (1e-11 of its
    largest value), so the bound is 1e-9."""
    case = os.path.join(os.path.dirname(HERE), "..", "cases", "coupled_small", "coupled_small.toml")
    compare_ranks(build, out, [], 1e-9, case=os.path.abspath(case))


def ranks_pressure_gradient_forms(build, out):
    """The central gradient (which reads the second ghost layer at slab edges) and the deposited
    reaction (which reads the ghosts of p and alpha_g): 1 and 2 ranks agree as in
    ranks_colliding."""
    compare_ranks(build, out, ["dem.grad_p=central", "dem.pressure_gradient_reaction=deposited"],
                  1e-9, case=SMALL)


def ranks_volume_fraction_without_feedback(build, out):
    """Without alpha_g feedback the parcels see the alpha_g of their own volume through the drag's
    volume-fraction factor (phi_cap 0.3), interpolated from cells up to the ghost layer: its ghost
    cells must hold the neighbour rank's (or the periodic image's) values, so that 1 and 2 ranks
    agree as in ranks_dilute. (Ghosts left at alpha_g = 1 passed every other check: the other
    runs without feedback have no volume-fraction factor.)"""
    compare_ranks(build, out, ["initial.state.v=-20.0", "dem.alpha_g_feedback=false",
                               "dem.variables.phi_cap=0.3"], 1e-11)


def bad_inputs(build, out):
    """Clear messages and a non-zero exit for bad coupled inputs."""
    cases = [
        (["dem.script=missing.liggghts"], "cannot open LIGGGHTS script"),
        (["grid.nx=100", "grid.ny=50"], "grid too fine for unresolved particles"),
        (["dem.variables.sphere_mass=0"], "not the sphere mass"),
        (["dem.variables.law=no_such_law"], "ERROR"),
        (["dem.unknown_key=1"], "unknown key 'dem.unknown_key'"),
        # Parcels beyond the gas domain used to feel the gas without the gas feeling them.
        (["dem.variables.x_hi=0.06"], "extends beyond the gas domain"),
        # A zero or negative step ran until the gas went unphysical (or backwards in time); a
        # tiny one crawled at one DEM step per gas step (N overflowed).
        (["dem.variables.dt=0"], "timestep 0 s: must be positive"),
        (["dem.variables.dt=-2e-7"], "timestep -2e-07 s: must be positive"),
        (["dem.variables.dt=1e-30"], "more than 1e+06 times smaller than the gas step"),
        # Only the first field's n_z entered the gas.
        (["dem.variables.second_field=1"], "more than one gas/field/external fix"),
        # Parcels moved out of an f side before the run: LIGGGHTS deleted them all at cfddem's
        # first `run 0`, and the run "completed" without parcels (particles.csv all NaN).
        (["dem.variables.x_boundary=f", "dem.variables.displace=0.05"],
         "128 of 128 parcels lie outside the box across a non-periodic side"),
        # Said only "more than one gas/drag fix": now which two, why, and what to do.
        (["dem.variables.second_drag=1"], "more than one gas/drag fix (drag, drag2): a coupled "
                                          "run deposits the exchange of one fix of each gas style"),
        # LIGGGHTS takes any -var: a misspelt name left the script's default in force.
        (["dem.variables.densty=10"], "key 'dem.variables.densty': the LIGGGHTS script"),
        (["dem.script=."], "cannot open LIGGGHTS script"),
        # A shrink-wrapped box grows with the parcels, out of the gas domain.
        (["dem.variables.x_boundary=s"], "boundary x is shrink-wrapped"),
        # A side periodic in LIGGGHTS alone moved parcels across a gas that does not wrap, and a
        # periodic box narrower than the gas wrapped them mid-domain (both ran to completion).
        (["boundary.x_min.type=wall", "boundary.x_max.type=wall"],
         "boundary x is periodic (p) but the gas's x sides are not"),
        (["dem.variables.x_hi=0.03"], "is not the periodic gas domain's [0, 0.04]"),
        # Without a timestep command LIGGGHTS runs at its default 1e-8 s, unannounced.
        (["dem.variables.set_timestep=0"], "sets no timestep"),
        # LIGGGHTS' "Atom types must start from 1", after cfddem's own `run 0 post no`.
        (["dem.variables.parcels=0"], "leaves no parcels (none created, or all deleted)"),
        # `quit` ended the process with exit code 1 and not a word, and no summary.json.
        (["dem.variables.quit=1"], "ended the process without an ERROR (its log's last line: quit)"),
        (["dem.interpolation=cell", "dem.grad_p=interpolant"],
         "'interpolant' needs dem.interpolation = \"triangle\""),
        (["dem.grad_p=upwind"], "dem.grad_p"),
        (["dem.pressure_gradient_reaction=none"], "dem.pressure_gradient_reaction"),
        # A DEM step of at least twice t_end "completed" at t = 0 without a step.
        (["dem.variables.dt=1e-3"], "the LIGGGHTS timestep 1.000e-03 s exceeds the gas step"),
        # A variable named only in a comment was taken as used, and the value had no effect.
        (["dem.variables.commented_out=1"], "never uses variable 'commented_out'"),
        # The error quoted the output line of the command before it, not the command.
        (["dem.variables.density=-2460"], "its command before the error: set"),
        # An error at the first run's set-up blamed cfddem's own `run 0 post no`, not the script.
        (["dem.variables.sphere_mass=0"],
         "its command before the error: run 0 post no (cfddem's own, after the script '"),
    ]
    for settings, expected in cases:
        result = run(build, os.path.join(out, str(abs(hash(expected)))), *settings, expect_exit=1,
                     case=SMALL if settings[0].startswith("dem.variables.density") else BOX)
        check(expected in result.stderr, f"{settings} -> '{expected}' in: {result.stderr.strip()[:160]}")
    where = os.path.join(out, str(abs(hash("ended the process without an ERROR (its log's last line: quit)"))))
    check(summary(where)["status"].startswith("error: LIGGGHTS: script ") and "must not 'quit'" in summary(where)["status"],
          f"a script's quit is recorded in summary.json: {summary(where)['status'][:100]}")
    # LIGGGHTS' own errors: one it stops with MPI_Abort (an error of one rank: read_data opens
    # its file on rank 0) printed nothing but Open MPI's banner, and one raised during a run left an earlier
    # run's "completed" summary.json in place. Now the ERROR line and the command before it are
    # printed, and summary.json says what stopped the run.
    for ranks in (1, 2):
        where = os.path.join(out, f"liggghts_abort_{ranks}")
        result = run(build, where, "dem.variables.data_file=/nonexistent/curtain.data", ranks=ranks,
                     case=SCENE, expect_exit=1)
        check("cfddem: LIGGGHTS: ERROR on proc 0: Cannot open file /nonexistent/curtain.data" in result.stderr
              and "its command before the error: read_data" in result.stderr
              and summary(where)["status"].startswith("error: LIGGGHTS: ERROR on proc 0"),
              f"{ranks} rank(s): an error LIGGGHTS aborts on is reported: {result.stderr.strip()[:160]}")
    where = os.path.join(out, "liggghts_error_in_run")
    run(build, where, "time.t_end=1e-5")
    result = run(build, where, "time.t_end=1e-4", "dem.variables.x_boundary=f", "dem.variables.lost=error",
                 "dem.variables.vx0=500.0", expect_exit=1)
    status = summary(where)["status"]
    check("cfddem: LIGGGHTS: ERROR: Lost atoms" in result.stderr and status.startswith("error: LIGGGHTS: ERROR: Lost atoms")
          and summary(where)["t_end"] > 0.0,
          f"an error inside a run is reported and recorded (status: {status[:60]}, t = {summary(where)['t_end']:.2e} s)")
    # Parcels leaving through an f side used to vanish without a word.
    where = os.path.join(out, "parcels_lost")
    result = run(build, where, "time.t_end=1e-4", "dem.variables.x_boundary=f", "dem.variables.vx0=500.0")
    warnings = summary(where)["warnings"]
    check(any("fewer in LIGGGHTS after this gas step" in w for w in warnings)
          and "fewer in LIGGGHTS after this gas step" in result.stderr
          and summary(where)["parcels"] < summary(where)["parcels_start"],
          f"lost parcels are warned about ({warnings})")
    # LIGGGHTS' warnings (here a gas fix on an empty group) reached only liggghts.screen.
    where = os.path.join(out, "liggghts_warning")
    result = run(build, where, "time.t_end=1e-5", "dem.variables.empty_group=1")
    expected = "LIGGGHTS: Fix gas/pressure_gradient (id pgrad): its group 'nobody' holds no parcel"
    check(any(w.startswith(expected) for w in summary(where)["warnings"]) and
          "cfddem: warning: " + expected in result.stderr,
          f"a LIGGGHTS warning is printed and in summary.json ({summary(where)['warnings']})")
    # A 1-D gas (one row, y walls) is uniform in y: the box's periodic y is no contradiction.
    run(build, os.path.join(out, "one_row"), "time.t_end=1e-5", "grid.ny=1", "boundary.y_min.type=wall",
        "boundary.y_max.type=wall")
    # A gas porosity under parcels that set alpha_g themselves: refused before any output is made.
    where = os.path.join(out, "porosity_and_parcels")
    os.makedirs(where, exist_ok=True)
    case = os.path.join(where, "box_porosity.toml")
    with open(BOX) as source, open(case, "w") as target:
        target.write(source.read() + "\n[[porosity]]\nx_min = 0.0\nx_max = 0.01\nalpha_g = 0.5\n")
    result = run(build, os.path.join(where, "out"), "dem.script=" + os.path.join(HERE, "cases", "in.box"),
                 case=case, expect_exit=1)
    check("box_porosity.toml: key 'porosity': [[porosity]] boxes and [dem] parcels cannot be combined"
          in result.stderr and not os.path.exists(os.path.join(where, "out")),
          f"porosity with parcels is refused: {result.stderr.strip()[:160]}")
    # Legitimate scripts the input checks must let through: one that inits LIGGGHTS before the
    # coupling attaches its field (write_data; the missing-field check once stopped it), and one
    # that uses a variable only in a file it jumps to (once refused as "never uses variable").
    written = os.path.join(out, "box.data")
    run(build, os.path.join(out, "write_data"), "time.t_end=1e-5", "dem.variables.write_data=1",
        f"dem.variables.data_out={written}")
    check(os.path.exists(written), "a script with write_data runs")
    jumping = os.path.join(out, "in.jump")
    with open(jumping, "w") as f:
        f.write(f"jump {os.path.join(HERE, 'cases', 'in.box')}\n")
    run(build, os.path.join(out, "jump"), "time.t_end=1e-5", f"dem.script={jumping}", "dem.variables.nz=1447")
    result = run(build, os.path.join(out, "jump_misspelt"), f"dem.script={jumping}", "dem.variables.nzz=1447",
                 expect_exit=1)
    check("never uses variable 'nzz'" in result.stderr, "a variable used only in a jumped-to file is accepted, "
          "a misspelt one still refused")
    # LIGGGHTS' dump command took a path with a space for two words.
    result = run(build, os.path.join(out, "with space"), "dem.dump_interval=1e-6", expect_exit=1)
    check("contains a space, tab, #, $ or quote" in result.stderr, "dump into a path with a space refused: "
          + result.stderr.strip()[-120:])
    run(build, os.path.join(out, "long_dump_interval"), "dem.dump_interval=1e20", "time.t_end=1e-5")
    dumps = [f for f in os.listdir(os.path.join(out, "long_dump_interval")) if f.endswith(".dump")]
    check(len(dumps) == 1, f"a dump interval longer than the run dumps once, at the start ({dumps})")
    # Uneven slabs must be cut where the gas has cell faces, and leave every rank some columns.
    result = run(build, os.path.join(out, "cuts"), "parallel.x_cuts=[0.0399]", ranks=2, expect_exit=1)
    check("fewer than 2 columns" in result.stderr, "bad parallel.x_cuts refused: " + result.stderr.strip()[:120])


def drag_unstable(build, out):
    """Parcels light enough that the drag becomes unstable (dt K/m_p >= 2) once the shock hits
    them: the run stops as unphysical at the end of that gas step, naming the time and the parcel,
    and keeps its outputs (it used to 'complete' with every parcel lost)."""
    result = run(build, out, "dem.variables.density=0.01", case=SMALL, expect_exit=3)
    check("beyond the stability limit" in result.stderr and "at t = " in result.stderr,
          "stopped: " + result.stderr.strip()[:200])
    # So light that dt K/m_p = 38 in the still gas, unstable from the set-up: it stopped with
    # exit 1 and left no summary.json. It now stops as one that becomes unstable, at t = 0.
    at_start = os.path.join(out, "from_the_start")
    early = run(build, at_start, "dem.variables.density=1e-5", case=SMALL, expect_exit=3)
    check("at t = 0.000000e+00 s" in early.stderr and "beyond the stability limit" in early.stderr,
          "unstable from the start: " + early.stderr.strip()[:200])
    check(summary(at_start)["status"].startswith("unphysical: at t = 0.000000e+00 s the drag on parcel")
          and os.path.exists(os.path.join(at_start, "probes.csv")),
          f"its summary and outputs at t = 0 are written: {summary(at_start)['status'][:100]}")
    s = summary(out)
    check(s["status"].startswith("unphysical: ") and "parcel" in s["status"],
          f"summary status: {s['status'][:100]}")
    t_stop = float(s["status"].split("at t = ")[1].split(" s")[0])
    particles = csv(os.path.join(out, "particles.csv"))
    check(particles["n"][-1] == s["parcels_start"] and t_stop - particles["t"][-1] < 1e-5,
          f"stopped at t = {t_stop:.3e} s, the step after the last record with all "
          f"{s['parcels_start']} parcels (t = {particles['t'][-1]:.3e} s)")
    # On 2 ranks the report is of the same onset (it was of the lowest rank's, a later step), and
    # the rank that found it prints the warning (LIGGGHTS' own print only on rank 0).
    two = run(build, os.path.join(out, "two_ranks"), "dem.variables.density=0.01", case=SMALL,
              ranks=2, expect_exit=3)
    onset = lambda text: text.split("stopped: ")[1].split(" is beyond")[0]
    check(onset(two.stderr) == onset(result.stderr), "2 ranks report the same onset: "
          + onset(two.stderr))
    check("dt K/m_p" in two.stdout + two.stderr and "WARNING" in two.stdout + two.stderr,
          "the warning is printed on 2 ranks")


def output_interval_below_dem_step(build, out):
    """Field snapshots more often than the DEM step: valid (each coupled step is one DEM step and
    takes the snapshots it passes); the time-stall check once stopped this run."""
    run(build, out, "time.t_end=4e-6", "output.field_interval=1e-7", case=SMALL)
    snapshots = csv(os.path.join(out, "snapshots.csv"))
    check(len(snapshots["t"]) >= 20 and abs(snapshots["t"][-1] - 4e-6) < 1e-7,
          f"{len(snapshots['t'])} snapshots up to t = {snapshots['t'][-1]:.3e} s")


def sample_on_update(build, out):
    """`sample on_update` (the gas sampled once per gas step): the exchange is still exactly what
    the gas loses, total energy closes to the same bound, and 1 vs 2 ranks agree."""
    COMMON_SETTINGS.append("dem.variables.sample=on_update")
    drag_momentum_exact(build, os.path.join(out, "momentum"))
    energy_total(build, os.path.join(out, "energy"))
    ranks_dilute(build, os.path.join(out, "ranks"))


CHECKS = {f.__name__: f for f in (drag_momentum_exact, momentum_exact_across_periodic_sides,
                                  pressure_gradient_momentum_exact,
                                  pressure_gradient_momentum_central, pressure_gradient_deposited,
                                  drag_momentum_with_alpha, heat_exact, energy_total,
                                  static_bed, dilute_cloud_ode, ranks_dilute, ranks_uneven_slabs, ranks_colliding,
                                  ranks_pressure_gradient_forms, ranks_volume_fraction_without_feedback,
                                  bad_inputs, drag_unstable, output_interval_below_dem_step,
                                  sample_on_update, substeps_within_cfl)}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[2] not in CHECKS:
        sys.exit(__doc__ + "\nchecks: " + ", ".join(CHECKS))
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    with tempfile.TemporaryDirectory() as directory:
        CHECKS[sys.argv[2]](sys.argv[1], directory)
