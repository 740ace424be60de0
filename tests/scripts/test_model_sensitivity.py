#!/usr/bin/python3
"""Tests of scripts/model_sensitivity.py's report (--report-only) on two synthetic runs of
tests/scripts/test_plot_shock_curtain.py, measured by scripts/plot_shock_curtain.py as the real
runs are (plain unittest; exit status 0 = all passed).

run: /usr/bin/python3 tests/scripts/test_model_sensitivity.py
"""
import csv
import json
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_plot_shock_curtain import ROOT, T_IMPACT, edit_summary, write_run  # noqa: E402

SCRIPT = ROOT / "scripts" / "model_sensitivity.py"
PLOT = ROOT / "scripts" / "plot_shock_curtain.py"
UPF_FACTOR = 1.25  # the variant's upstream front runs this much ahead of the reference's
SHORT_RECORD_S = 6e-3  # a variant's record that ends this long after the impact


def edit_column(path, column, edit):
    """Replaces a column of a CSV written by write_run with edit(column values)."""
    with open(path) as f:
        header = f.readline().strip()
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    k = header.split(",").index(column)
    table[:, k] = edit(table[:, k])
    np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.10e")


def end_records_at(d, t_end):
    """Cuts the run's time records after t_end, as a run with time.t_end = t_end leaves them."""
    for name, header_lines in (("particles.csv", 1), ("probes.csv", 1), ("row_history.csv", 1)):
        lines = (d / name).read_text().splitlines(keepends=True)
        kept = lines[:header_lines] + [line for line in lines[header_lines:] if float(line.split(",")[0]) <= t_end]
        (d / name).write_text("".join(kept))


def synthetic_run(directory, dem_seconds, upf_factor=1.0, particles_reach_p2=True, t_end=None, status=None):
    d = write_run(directory)
    edit_summary(d, exchange_heat_after_impact=5.0e4, wall_seconds_by_phase={"dem": dem_seconds})
    if t_end is not None:
        edit_summary(d, t_end=t_end)
        end_records_at(d, t_end)
    if status is not None:
        edit_summary(d, status=status)
    edit_column(d / "particles.csv", "upf", lambda upf: upf_factor * upf)
    if not particles_reach_p2:  # as without alpha_g feedback: alpha_g at P2 stays 1
        edit_column(d / "probes.csv", "P2_alpha_g", np.ones_like)
    subprocess.run([sys.executable, str(PLOT), str(d), "--incomplete"], check=True, capture_output=True)
    return d


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="test_model_sensitivity_"))
        synthetic_run(cls.tmp / "reference", 2.0)
        synthetic_run(cls.tmp / "heat_off", 1.5, UPF_FACTOR)
        synthetic_run(cls.tmp / "alpha_g_off", 1.8, particles_reach_p2=False)
        synthetic_run(cls.tmp / "psi_off", 1.9, t_end=T_IMPACT + SHORT_RECORD_S)
        # A run that stopped (plotted anyway) and one that failed before any plot.
        synthetic_run(cls.tmp / "hertz", 1.0, status="error: hertz.csv: cannot write")
        (cls.tmp / "hooke").mkdir()
        (cls.tmp / "hooke" / "run.log").write_text("cfddem: error\n")
        cls.proc = subprocess.run([sys.executable, str(SCRIPT), "--out", str(cls.tmp), "--report-only"],
                                  capture_output=True, text=True)
        with open(cls.tmp / "model_sensitivity.csv") as f:
            cls.rows = {r["variant"]: r for r in csv.DictReader(f)}
        cls.table = (cls.tmp / "model_sensitivity.md").read_text()
        cls.numbers = json.loads((cls.tmp / "reference" / "validation_numbers.json").read_text())

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def cells(self, variant):
        line = next(line for line in self.table.splitlines() if line.startswith(f"| {variant} |"))
        return [c.strip() for c in line.strip("|").split("|")][1:]

    def test_runs_and_writes_the_figure(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertTrue((self.tmp / "model_sensitivity.png").stat().st_size > 10000)

    def test_csv_holds_the_measured_numbers(self):
        self.assertEqual(set(self.rows), {"reference", "heat_off", "alpha_g_off", "psi_off"})
        ref = self.rows["reference"]
        self.assertEqual(float(ref["p_P2_transmitted_xt_2ms_Pa"]), self.numbers["p_P2_transmitted_xt_2ms_Pa"])
        self.assertEqual(float(ref["t_particles_at_P2_s"]), self.numbers["t_particles_at_P2_s"])
        self.assertEqual(float(ref["dpf_8ms_m"]), self.numbers["fronts_m"]["8ms"]["dpf"])
        self.assertEqual(float(self.rows["heat_off"]["dem_s"]), 1.5)

    def test_differences_to_the_paper(self):
        # Column 2 is the transmitted pressure, paper 200 kPa.
        expected = 100 * (self.numbers["p_P2_transmitted_xt_2ms_Pa"] / 200e3 - 1)
        self.assertIn(f"({expected:+.0f} %)", self.cells("reference")[1])

    def test_differences_to_the_reference_where_the_paper_gives_none(self):
        # Column 4 is the UPF at 4 ms, which the paper gives only as a figure.
        self.assertIn(f"({100 * (UPF_FACTOR - 1):+.0f} %)", self.cells("heat_off")[3])
        self.assertNotIn("%", self.cells("reference")[3])

    def test_a_run_whose_particles_never_reach_p2(self):
        # Column 3 is the particles' arrival at P2: no number, no difference.
        self.assertEqual(self.rows["alpha_g_off"]["t_particles_at_P2_s"], "")  # an empty CSV field
        self.assertEqual(self.cells("alpha_g_off")[2], "—")

    def test_a_short_record_is_tabulated_with_a_note(self):
        self.assertAlmostEqual(float(self.rows["psi_off"]["means_until_s"]), SHORT_RECORD_S, delta=2e-5)
        note = f"- `psi_off`: its record ends at {1e3 * SHORT_RECORD_S:.2f} ms after the impact"
        self.assertIn(note, self.table)
        self.assertIn("psi_off", self.proc.stderr)
        self.assertNotIn("`reference`: its record ends", self.table)

    def test_runs_that_did_not_complete_are_left_out_with_a_note(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertNotIn("| hertz |", self.table)
        self.assertNotIn("| hooke |", self.table)
        self.assertIn("- `hertz`: left out", self.table)
        self.assertIn("did not complete (status: error: hertz.csv: cannot write)", self.table)
        self.assertIn("- `hooke`: left out", self.table)
        self.assertIn("no validation_numbers.json", self.table)
        self.assertIn("variant hooke left out", self.proc.stderr)

    def test_a_numbers_file_without_a_number_is_named(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp) / "reference"
            shutil.copytree(self.tmp / "reference", d)
            numbers = json.loads((d / "validation_numbers.json").read_text())
            del numbers["means_per_particle"]
            (d / "validation_numbers.json").write_text(json.dumps(numbers))
            proc = subprocess.run([sys.executable, str(SCRIPT), "--out", tmp, "--report-only"],
                                  capture_output=True, text=True)
        self.assertNotEqual(proc.returncode, 0)  # nothing left to tabulate
        self.assertIn("validation_numbers.json: no 'means_per_particle'", proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)

    def test_unknown_variant_is_refused(self):
        proc = subprocess.run([sys.executable, str(SCRIPT), "--out", str(self.tmp), "--only", "no_such"],
                              capture_output=True, text=True)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("unknown variant(s) no_such", proc.stderr)


if __name__ == "__main__":
    unittest.main()
