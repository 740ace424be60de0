#!/usr/bin/python3
"""Tests of scripts/plot_shock_curtain.py on a small synthetic run written here (plain unittest;
exit status 0 = all passed).

run: /usr/bin/python3 tests/scripts/test_plot_shock_curtain.py
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "plot_shock_curtain.py"
PYTHON = sys.executable

P_AMB = 101325.0
T_IMPACT = 1.5e-3
T_P1_INCIDENT = T_IMPACT - 0.732 / 569.8   # incident shock passes P1
T_P1_REFLECTED = T_IMPACT + 3.0e-3         # reflected wave reaches P1
T_P2_TRANSMITTED = T_IMPACT + 1.3e-3       # transmitted shock reaches P2
T_LEAVES = T_IMPACT + 0.05e-3              # transmitted shock leaves the curtain (x = 0.024)
T_P2_PARTICLES = T_IMPACT + 7.5e-3         # alpha_g at P2 starts to fall (ramp to 0.95 in 0.1 ms)
TRANSMITTED_SPEED = 450.0
DPF_ACCEL = (0.608 - 0.024) / 8.5e-3 ** 2  # DPF = 0.024 + a t'^2 reaches P2 at 8.5 ms
NX, NY = 100, 10
X_MIN, X_MAX, Y_MIN, Y_MAX = -1.0, 1.0, 0.0, 0.2
ENERGY = {"energy_in_left_boundary": 5.0e4, "kinetic_energy_flux_in_left_boundary": 7.0e4,
          "exchange_heat": 8.4e3, "exchange_drag_work": 1.0e3,
          "exchange_pressure_gradient_work": 2.0e2}
PNGS = ["fig3_xt_pressure.png", "fig4_probe_pressure.png", "fig5_fronts.png",
        "fig6_pressure_snapshots.png", "fig7_forces.png", "fig8_heat_re.png", "fig9_vs_height.png"]


def step(t, t0, low, high, rise=5e-6):
    return low + (high - low) * np.clip((t - t0) / rise, 0.0, 1.0)


def p1(t):
    p = step(t, T_P1_INCIDENT, P_AMB, 310e3) + 2e3 * np.sin(2e4 * t) * (t > T_P1_INCIDENT + 1e-5)
    reflected = step(t, T_P1_REFLECTED, 0.0, 340e3, rise=2e-5)
    decay = np.clip(t - (T_P1_REFLECTED + 0.8e-3), 0.0, None) * 1e8  # falls after 0.8 ms
    return p + reflected - decay


def p2(t):
    return step(t, T_P2_TRANSMITTED, P_AMB, 200e3) + 1e6 * np.clip(t - T_P2_TRANSMITTED, 0, None)


def p_top_row(x, t):
    """Top-wall pressure: ambient, incident shock left of the curtain, transmitted one right."""
    p = np.full((len(t), len(x)), P_AMB)
    tt = t[:, None]
    xx = x[None, :]
    incident = (xx < 0.0) & (xx < 569.8 * (tt - T_IMPACT))
    p = np.where(incident, 310e3, p)
    front = 0.024 + TRANSMITTED_SPEED * (tt - T_LEAVES)
    transmitted = (xx > 0.024) & (xx < front) & (tt > T_LEAVES)
    return np.where(transmitted, 200e3, p)


def edit_summary(directory, **changes):
    """Sets keys of the summary.json a write_run wrote."""
    path = Path(directory) / "summary.json"
    path.write_text(json.dumps({**json.loads(path.read_text()), **changes}))


def write_run(directory, parts=("probes", "row", "particles", "snapshots")):
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    summary = dict(t_impact=T_IMPACT, t_end=12e-3, wall_seconds=1.0, cfd_steps=10, dem_steps=100,
                   parcels=50, x_min=X_MIN, x_max=X_MAX, y_min=Y_MIN, y_max=Y_MAX, nx=NX, ny=NY,
                   **ENERGY)
    (d / "summary.json").write_text(json.dumps(summary))
    t = np.arange(0.0, 12e-3 + 1e-12, 1e-6)
    if "probes" in parts:
        cols = ["t"]
        data = [t]
        for name, p, alpha in (("P1", p1(t), 1 + 0 * t),
                               ("P2", p2(t), step(t, T_P2_PARTICLES, 1.0, 0.95, rise=1e-4))):
            cols += [f"{name}_{q}" for q in ("p", "T", "u", "v", "rho", "alpha_g")]
            data += [p, 293 + 0 * t, 0 * t, 0 * t, p / (287 * 293), alpha]
        np.savetxt(d / "probes.csv", np.column_stack(data), delimiter=",",
                   header=",".join(cols), comments="", fmt="%.10e")
    if "row" in parts:
        x = X_MIN + (np.arange(NX) + 0.5) * (X_MAX - X_MIN) / NX
        tr = np.arange(0.0, 12e-3 + 1e-12, 1e-5)
        with open(d / "row_history.csv", "w") as f:
            f.write("x," + ",".join(f"{v:.10e}" for v in x) + "\n")
            for ti, row in zip(tr, p_top_row(x, tr)):
                f.write(f"{ti:.10e}," + ",".join(f"{v:.10e}" for v in row) + "\n")
    if "particles" in parts:
        tp = np.arange(0.0, 12e-3 + 1e-12, 1e-5)
        tq = np.clip(tp - T_IMPACT, 0.0, None)
        on = (tp >= T_IMPACT).astype(float)
        cols = dict(t=tp, n=np.full_like(tp, 50), upf=3.0 * tq ** 2, dpf=0.024 + DPF_ACCEL * tq ** 2,
                    u_mean=10 * tq, T_mean=293 + 1000 * tq, drag_x_mean=0.01 * on,
                    pgrad_x_mean=0.005 * np.exp(-tq / 2e-3) * on, contact_x_mean=0 * tp,
                    heat_mean=2.0 * on, re_mean=5e4 * on)
        np.savetxt(d / "particles.csv", np.column_stack(list(cols.values())), delimiter=",",
                   header=",".join(cols), comments="", fmt="%.10e")
    if "snapshots" in parts:
        rng = np.random.default_rng(3)
        times = [0.0, T_IMPACT + 0.01e-3, T_IMPACT + 1.0e-3, T_IMPACT + 2.0e-3]
        with open(d / "snapshots.csv", "w") as f:
            f.write("index,t\n")
            for k, ts in enumerate(times):
                f.write(f"{k},{ts:.10e}\n")
        xc = X_MIN + (np.arange(NX) + 0.5) * (X_MAX - X_MIN) / NX
        for k, ts in enumerate(times):
            row = p_top_row(xc, np.array([ts]))[0]
            p = np.tile(row, (NY, 1)) * (1 + 0.05 * np.linspace(0, 1, NY))[:, None]
            with h5py.File(d / f"fields_{k:04d}.h5", "w") as f:
                for name, v in (("rho", p / (287 * 293)), ("u", 0 * p), ("v", 0 * p), ("p", p),
                                ("T", 293 + 0 * p), ("alpha_g", 1 + 0 * p)):
                    f.create_dataset(name, data=v)
                f.attrs["time"] = ts
            y0 = rng.uniform(0.0, 0.2, 50)
            xs = rng.uniform(0.0, 0.024, 50) + 2.0 * max(0.0, ts - T_IMPACT)
            table = np.column_stack([np.arange(1, 51), xs, y0, y0, 0 * y0, -1 + 0 * y0,
                                     293 + 0 * y0, 0.02 - 0.05 * y0, 0.004 + 0 * y0,
                                     rng.normal(0, 0.5, 50), 3.0 - 5.0 * y0, 5e4 + 0 * y0])
            np.savetxt(d / f"parcels_{k:04d}.csv", table, delimiter=",", comments="",
                       header="id,x,y,y0,vx,vy,T,drag_x,pgrad_x,contact_x,heat,re", fmt="%.8e")
    return d


def run_script(*args):
    return subprocess.run([PYTHON, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


class FullRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_plot_shock_curtain_")
        cls.dir = write_run(os.path.join(cls.tmp, "run"))
        cls.exp = Path(cls.tmp) / "exp.csv"
        cls.exp.write_text("probe,t_ms,p_kPa\nP1,-1,101\nP1,0,310\nP1,3.2,640\nP2,1.5,198\n")
        cls.proc = run_script(cls.dir, "--experiment", cls.exp)
        assert cls.proc.returncode == 0, cls.proc.stdout + cls.proc.stderr
        cls.numbers = json.loads((cls.dir / "validation_numbers.json").read_text())
        cls.budget = json.loads((cls.dir / "energy_budget.json").read_text())

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_pngs_written(self):
        import matplotlib.image as mpimg
        for name in PNGS:
            path = self.dir / name
            self.assertTrue(path.exists(), name)
            self.assertEqual(path.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", name)
            image = mpimg.imread(path)
            self.assertGreater(image.shape[0], 300, name)
            self.assertGreater(image.shape[1], 500, name)
            self.assertGreater(float(image[..., :3].std()), 0.02, name)  # not blank

    def test_plateaus(self):
        v = self.numbers
        self.assertAlmostEqual(v["p_P1_incident_plateau_Pa"], 310e3, delta=0.005 * 310e3)
        self.assertAlmostEqual(v["p_P1_reflected_plateau_Pa"], 650e3, delta=0.005 * 650e3)
        self.assertAlmostEqual(v["p_P2_transmitted_plateau_Pa"], 200.25e3, delta=0.003 * 200e3)
        self.assertAlmostEqual(v["transmitted_to_incident"], 200.25 / 310, delta=0.01)

    def test_arrivals(self):
        v = self.numbers
        self.assertAlmostEqual(v["t_P1_incident_arrival_s"], T_P1_INCIDENT - T_IMPACT, delta=5e-6)
        # 1.2 x 310 kPa is crossed 1.2*310-310 / 340 of the way up the 20 us reflected ramp
        self.assertAlmostEqual(v["t_P1_reflected_arrival_s"],
                               T_P1_REFLECTED - T_IMPACT + 2e-5 * 62 / 340, delta=3e-6)
        self.assertAlmostEqual(v["t_P2_transmitted_arrival_s"], T_P2_TRANSMITTED - T_IMPACT,
                               delta=5e-6)
        window = v["plateau_windows_s"]["P2_transmitted"]
        self.assertAlmostEqual(window[1] - window[0], 0.5e-3, places=12)

    def test_emergence(self):
        v = self.numbers
        self.assertAlmostEqual(v["x_emergence_cell_m"], 0.03, places=9)
        expected = T_LEAVES - T_IMPACT + (0.03 - 0.024) / TRANSMITTED_SPEED
        self.assertAlmostEqual(v["t_shock_emergence_s"], expected, delta=1.1e-5)

    def test_fronts(self):
        v = self.numbers
        self.assertAlmostEqual(v["t_dpf_reaches_P2_s"], 8.5e-3, delta=2e-6)
        for ms in (1, 2, 4, 6, 8, 10):
            f = v["fronts_m"][f"{ms}ms"]
            self.assertAlmostEqual(f["dpf"], 0.024 + DPF_ACCEL * (ms * 1e-3) ** 2, delta=2e-4)
            self.assertAlmostEqual(f["upf"], 3.0 * (ms * 1e-3) ** 2, delta=1e-6)

    def test_particles_at_P2(self):
        # 1 - alpha_g crosses 1e-6 after 1e-6 / 0.05 of the 0.1 ms ramp
        self.assertAlmostEqual(self.numbers["t_particles_at_P2_s"],
                               T_P2_PARTICLES - T_IMPACT + 1e-4 * 1e-6 / 0.05, delta=1e-9)

    def test_transmitted_on_the_xt_diagram(self):
        # At 2 ms the top row holds 200 kPa from the DPF (0.056 m) to the transmitted shock
        self.assertAlmostEqual(self.numbers["p_P2_transmitted_xt_2ms_Pa"], 200e3, places=3)
        self.assertAlmostEqual(self.numbers["transmitted_xt_2ms_to_incident"], 200 / 310,
                               delta=0.005)

    def test_contact_statistics(self):
        c = self.numbers["contact_in_contact_N"]
        # the snapshots at 0.01, 1 and 2 ms after impact
        self.assertEqual(len(c["snapshots_ms"]), 3)
        values, drags = [], []
        for k in (1, 2, 3):
            table = np.genfromtxt(self.dir / f"parcels_{k:04d}.csv", delimiter=",", names=True)
            values.append(np.abs(table["contact_x"]))
            drags.append(np.abs(table["drag_x"]))
        values = np.concatenate(values)
        self.assertEqual(c["samples_in_contact"], len(values))
        self.assertAlmostEqual(c["p99"], float(np.percentile(values, 99)), places=12)
        self.assertAlmostEqual(c["max"], float(values.max()), places=12)
        self.assertAlmostEqual(c["mean_abs_drag"], float(np.mean(np.concatenate(drags))), places=12)

    def test_means(self):
        m = self.numbers["means_per_particle"]
        self.assertAlmostEqual(m["drag_x_N_mean_0_10ms"], 0.01, places=9)
        self.assertAlmostEqual(m["heat_W_mean_0_10ms"], 2.0, places=9)
        self.assertAlmostEqual(m["re_mean_0_10ms"], 5e4, places=3)
        self.assertAlmostEqual(m["drag_x_N_at_1ms"], 0.01, places=9)
        self.assertAlmostEqual(m["T_K_at_1ms"], 294.0, places=6)
        self.assertAlmostEqual(m["interval_covered_s"][1], 10e-3, delta=1e-9)

    def test_energy_budget(self):
        b = self.budget
        self.assertAlmostEqual(b["fraction_heat_of_total"], 8.4e3 / 5.0e4, places=12)
        self.assertAlmostEqual(b["fraction_heat_of_kinetic"], 8.4e3 / 7.0e4, places=12)
        self.assertAlmostEqual(b["fraction_drag_work_of_total"], 1.0e3 / 5.0e4, places=12)
        self.assertAlmostEqual(b["mean_rate_exchange_heat_W_per_m"], 8.4e3 / (12e-3 - T_IMPACT),
                               places=6)
        # particles.csv: 50 parcels x 1447 x 2 W over 10.5 ms
        self.assertAlmostEqual(b["heat_from_particles_csv_J_per_m"], 50 * 1447 * 2.0 * 10.5e-3,
                               delta=1.0)
        for key in ("energy_in_left_boundary_J_per_m", "exchange_heat_J_per_m",
                    "fraction_*_of_total"):
            self.assertIn(key, b["definitions"])

    def test_definitions_and_table_printed(self):
        self.assertIn("p_P1_reflected_plateau_Pa", self.numbers["definitions"])
        self.assertIn("energy budget", self.proc.stdout)
        self.assertIn("heat to particles", self.proc.stdout)


class PartialRuns(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="test_plot_shock_curtain_part_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_only_probes(self):
        d = write_run(os.path.join(self.tmp, "run"), parts=("probes",))
        proc = run_script(d)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertTrue((d / "fig4_probe_pressure.png").exists())
        for name in PNGS:
            if name != "fig4_probe_pressure.png":
                self.assertFalse((d / name).exists(), name)
        self.assertIn("skipped", proc.stdout)
        v = json.loads((d / "validation_numbers.json").read_text())
        self.assertIsNone(v["t_dpf_reaches_P2_s"])
        self.assertIsNone(v["t_shock_emergence_s"])
        self.assertAlmostEqual(v["p_P1_incident_plateau_Pa"], 310e3, delta=0.005 * 310e3)

    def test_missing_summary(self):
        d = Path(self.tmp) / "empty"
        d.mkdir()
        proc = run_script(d)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("summary.json", proc.stderr)

    def test_missing_directory(self):
        proc = run_script(Path(self.tmp) / "nowhere")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("not a directory", proc.stderr)

    def test_bad_experiment_file(self):
        d = write_run(os.path.join(self.tmp, "run"), parts=("probes",))
        bad = Path(self.tmp) / "bad.csv"
        bad.write_text("a,b\n1,2\n")
        proc = run_script(d, "--experiment", bad)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("probe,t_ms,p_kPa", proc.stderr)
        proc = run_script(d, "--experiment", Path(self.tmp) / "none.csv")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("--experiment", proc.stderr)
        # A row that is not numbers, or a directory, gave a traceback.
        bad.write_text("probe,t_ms,p_kPa\nP1,abc,1\n")
        proc = run_script(d, "--experiment", bad)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("line 2: t_ms and p_kPa must be numbers", proc.stderr)
        proc = run_script(d, "--experiment", self.tmp)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("--experiment", proc.stderr)

    def test_t_impact_not_a_number(self):
        d = write_run(os.path.join(self.tmp, "run"), parts=("probes",))
        edit_summary(d, t_impact="abc")
        proc = run_script(d)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("t_impact = 'abc' is not a number", proc.stderr)

    def test_incomplete_run_is_refused(self):
        # A run that stopped early was plotted and its numbers written as if it were the scene's.
        d = write_run(os.path.join(self.tmp, "run"), parts=("probes",))
        edit_summary(d, status="unphysical: unphysical gas state at t = 0.0004 s")
        proc = run_script(d)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("did not complete", proc.stderr)
        self.assertFalse((d / "validation_numbers.json").exists())
        proc = run_script(d, "--incomplete")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertTrue((d / "validation_numbers.json").exists())

    def test_no_reflection_in_record(self):
        d = write_run(os.path.join(self.tmp, "run"), parts=("probes",))
        text = (d / "probes.csv").read_text().split("\n")
        # keep the rows up to 1 ms after impact: no reflected wave at P1 yet
        header, rows = text[0], [r for r in text[1:] if r and float(r.split(",")[0]) < 2.5e-3]
        (d / "probes.csv").write_text("\n".join([header] + rows) + "\n")
        proc = run_script(d)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        v = json.loads((d / "validation_numbers.json").read_text())
        self.assertIsNone(v["t_P1_reflected_arrival_s"])
        self.assertIsNone(v["p_P1_reflected_plateau_Pa"])
        self.assertAlmostEqual(v["p_P1_incident_plateau_Pa"], 310e3, delta=0.005 * 310e3)
        self.assertTrue(math.isfinite(v["t_P1_incident_arrival_s"]))


if __name__ == "__main__":
    unittest.main()
