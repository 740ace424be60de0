#!/usr/bin/python3
"""scripts/plot_gas_run.py: plots of a complete gas run; for a directory it cannot plot, a message
naming the file and a non-zero exit, before any figure is written (it used to give tracebacks,
and to write the probe figure of a run that had stopped before its centre line)."""
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "plot_gas_run.py"
PROBES = "t,a_p,a_T,a_u,a_v,a_rho,a_alpha_g\n0,1e5,300,0,0,1.16,1\n1e-3,2e5,400,10,0,1.7,1\n"
CENTERLINE = "x,rho,u,v,p,T,alpha_g\n0,1.16,0,0,1e5,300,1\n1,1.7,10,0,2e5,400,1\n"


def plot(directory):
    return subprocess.run(["/usr/bin/python3", str(SCRIPT), str(directory)], capture_output=True,
                          text=True)


class PlotGasRun(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp())

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_complete_run(self):
        (self.tmp / "probes.csv").write_text(PROBES)
        (self.tmp / "final_centerline.csv").write_text(CENTERLINE)
        proc = plot(self.tmp)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertTrue((self.tmp / "probes_pressure.png").exists())
        self.assertTrue((self.tmp / "centerline.png").exists())

    def test_run_without_centerline(self):
        (self.tmp / "probes.csv").write_text(PROBES)
        proc = plot(self.tmp)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("final_centerline.csv: missing", proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)
        self.assertFalse((self.tmp / "probes_pressure.png").exists())

    def test_truncated_probes(self):
        (self.tmp / "probes.csv").write_text(PROBES + "2e-3,3e5")
        (self.tmp / "final_centerline.csv").write_text(CENTERLINE)
        proc = plot(self.tmp)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("probes.csv: not a table of numbers", proc.stderr)

    def test_not_a_directory(self):
        proc = plot(self.tmp / "nowhere")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("not a directory", proc.stderr)


if __name__ == "__main__":
    unittest.main()
