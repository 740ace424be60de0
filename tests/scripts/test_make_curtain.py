#!/usr/bin/python3
"""Tests of scripts/make_curtain.py (plain unittest; exit status 0 = all passed).

run: /usr/bin/python3 tests/scripts/test_make_curtain.py
"""
import importlib.util
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "make_curtain.py"
PYTHON = sys.executable

spec = importlib.util.spec_from_file_location("make_curtain", SCRIPT)
mc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mc)

D = 0.0009
W = 0.024
H = 0.2


def run(*args):
    return subprocess.run([PYTHON, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def read_data(path):
    """Independent reader of the data file: header counts, box, Atoms and Velocities."""
    lines = Path(path).read_text().split("\n")
    header = {}
    for line in lines[1:]:
        text = line.split("#")[0].strip()
        if text in ("Atoms", "Velocities"):
            break
        if not text:
            continue
        words = text.split()
        if text.endswith("atom types"):
            header["atom types"] = int(words[0])
        elif text.endswith("atoms"):
            header["atoms"] = int(words[0])
        elif text.endswith(("xlo xhi", "ylo yhi", "zlo zhi")):
            header[words[2] + " " + words[3]] = (float(words[0]), float(words[1]))
    sections = {}
    name = None
    for line in lines:
        text = line.strip()
        if text in ("Atoms", "Velocities"):
            name = text
            sections[name] = []
        elif name and text:
            sections[name].append([float(w) for w in text.split()])
    return header, np.array(sections["Atoms"]), np.array(sections["Velocities"])


def min_pair_distance(pos):
    """Brute force in chunks (deliberately not the generator's cell list)."""
    best = math.inf
    for a in range(0, len(pos), 256):
        block = pos[a:a + 256]
        d2 = ((block[:, None, :] - pos[None, :, :]) ** 2).sum(axis=-1)
        for k in range(len(block)):
            d2[k, a + k] = math.inf
        best = min(best, float(d2.min()))
    return math.sqrt(best)


class CurtainFile(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_make_curtain_")
        cls.path = os.path.join(cls.tmp, "curtain.data")
        t0 = time.perf_counter()
        cls.result = run("--parcels", 3093, "--out", cls.path, "--seed", 42)
        cls.seconds = time.perf_counter() - t0
        assert cls.result.returncode == 0, cls.result.stderr
        cls.header, cls.atoms, cls.vel = read_data(cls.path)
        cls.profile = mc.FreeFallProfile(H, 0.24, 0.58, 9.81)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_header_and_count(self):
        self.assertEqual(self.header["atoms"], 3093)
        self.assertEqual(self.header["atom types"], 1)
        self.assertEqual(self.header["xlo xhi"], (-1.0, 1.0))
        self.assertEqual(self.header["ylo yhi"], (0.0, 0.2))
        self.assertEqual(self.header["zlo zhi"], (-0.0005, 0.0005))
        self.assertEqual(self.atoms.shape, (3093, 7))
        self.assertEqual(self.vel.shape, (3093, 7))
        np.testing.assert_array_equal(self.atoms[:, 0], np.arange(1, 3094))
        np.testing.assert_array_equal(self.vel[:, 0], np.arange(1, 3094))
        np.testing.assert_array_equal(self.atoms[:, 1], 1)
        np.testing.assert_array_equal(self.atoms[:, 2], D)
        np.testing.assert_array_equal(self.atoms[:, 3], 2460)
        np.testing.assert_array_equal(self.atoms[:, 6], 0)

    def test_header_lines_fit_liggghts_line_buffer(self):
        for line in Path(self.path).read_text().split("\n")[:20]:
            self.assertLess(len(line), 256, line)

    def test_no_overlaps(self):
        self.assertGreaterEqual(min_pair_distance(self.atoms[:, 4:6]), D)

    def test_inside_curtain(self):
        x, y = self.atoms[:, 4], self.atoms[:, 5]
        self.assertGreaterEqual(x.min(), 0.0 + D / 2)
        self.assertLessEqual(x.max(), W - D / 2)
        self.assertGreaterEqual(y.min(), D / 2)
        self.assertLessEqual(y.max(), H - D / 2)

    def test_density_follows_alpha_profile(self):
        y = self.atoms[:, 5]
        edges = np.linspace(D / 2, H - D / 2, 11)
        counts = np.histogram(y, bins=edges)[0]
        total = self.profile.alpha_integral(edges[0], edges[-1])
        expected = np.array([3093 * self.profile.alpha_integral(a, b) / total
                             for a, b in zip(edges[:-1], edges[1:])])
        # stratified sampling is far tighter than Poisson; allow 3 Poisson sigmas anyway
        np.testing.assert_array_less(np.abs(counts - expected), 3 * np.sqrt(expected) + 2)
        # the top tenth must hold about 2.4x / (mean ratio) the bottom tenth's parcels
        ratio_expected = expected[-1] / expected[0]
        self.assertAlmostEqual(counts[-1] / counts[0], ratio_expected, delta=0.15 * ratio_expected)
        # x is uniform: the left and right halves of the width hold half each
        left = np.count_nonzero(self.atoms[:, 4] < W / 2)
        self.assertLess(abs(left - 3093 / 2), 3 * math.sqrt(3093 / 4))

    def test_velocities_free_fall(self):
        y = self.atoms[:, 5]
        v = np.sqrt(self.profile.v_top ** 2 + 2 * 9.81 * (H - y))
        np.testing.assert_allclose(-self.vel[:, 2], v, rtol=1e-9)
        np.testing.assert_array_equal(self.vel[:, 1], 0)
        np.testing.assert_array_equal(self.vel[:, 3:], 0)
        self.assertTrue(0.85 < -self.vel[:, 2].max() < 0.91)  # near v_top at the top
        self.assertTrue(2.15 < -self.vel[:, 2].min() < 2.18)  # near v_bottom at the bottom

    def test_summary_line(self):
        out = self.result.stdout.strip().split("\n")
        self.assertEqual(len(out), 1)
        self.assertIn("3093 parcels", out[0])
        self.assertIn("v_top = 0.9004 m/s", out[0])
        self.assertIn("v_bottom = 2.1759 m/s", out[0])

    def test_fast(self):
        self.assertLess(self.seconds, 5.0)  # ~0.7 s here including the interpreter start

    def test_same_seed_same_file(self):
        again = os.path.join(self.tmp, "again.data")
        other = os.path.join(self.tmp, "other.data")
        self.assertEqual(run("--parcels", 3093, "--out", again, "--seed", 42).returncode, 0)
        self.assertEqual(run("--parcels", 3093, "--out", other, "--seed", 43).returncode, 0)
        self.assertEqual(Path(again).read_bytes(), Path(self.path).read_bytes())
        self.assertNotEqual(Path(other).read_bytes(), Path(self.path).read_bytes())

    @unittest.skipUnless(shutil.which("liggghts"), "liggghts not installed")
    def test_liggghts_reads_it(self):
        script = os.path.join(self.tmp, "in.read")
        log = os.path.join(self.tmp, "log.read")
        Path(script).write_text(
            "atom_style granular\natom_modify map array\ndimension 2\nboundary f f p\n"
            "newton off\ncommunicate single vel yes\nunits si\n"
            f"read_data {self.path}\n"
            "variable n equal count(all)\nvariable vy equal vcm(all,y)\n"
            'print "RESULT ${n} ${vy}"\n')
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        proc = subprocess.run(["liggghts", "-in", script, "-log", log, "-screen", "none"],
                              capture_output=True, text=True, env=env, cwd=self.tmp, timeout=120)
        text = Path(log).read_text() if os.path.exists(log) else ""
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr + text)
        self.assertIn("3093 velocities", text)
        result = [line for line in text.split("\n") if line.startswith("RESULT")][0].split()
        self.assertEqual(int(result[1]), 3093)
        self.assertAlmostEqual(float(result[2]), self.vel[:, 2].mean(), places=6)


class Profiles(unittest.TestCase):
    def test_free_fall_numbers(self):
        prof = mc.FreeFallProfile(H, 0.24, 0.58, 9.81)
        ratio = 0.58 / 0.24
        self.assertAlmostEqual(prof.v_top, math.sqrt(2 * 9.81 * H / (ratio ** 2 - 1)), places=12)
        self.assertAlmostEqual(prof.v_top, 0.9004, places=4)
        self.assertAlmostEqual(prof.v_bottom, 2.1759, places=4)
        self.assertAlmostEqual(float(prof.speed(0.0)), prof.v_bottom, places=12)
        self.assertAlmostEqual(float(prof.alpha(H)), 0.58, places=12)
        self.assertAlmostEqual(float(prof.alpha(0.0)), 0.24, places=12)
        # constant mass flux
        y = np.linspace(0, H, 7)
        np.testing.assert_allclose(prof.alpha(y) * prof.speed(y), 0.58 * prof.v_top, rtol=1e-12)

    def test_integral_and_inverse_cdf(self):
        prof = mc.FreeFallProfile(H, 0.24, 0.58, 9.81)
        y = np.linspace(0.0, H, 200001)
        a = prof.alpha(y)
        numeric = float(np.sum(0.5 * (a[1:] + a[:-1]) * np.diff(y)))
        self.assertAlmostEqual(float(prof.alpha_integral(0.0, H)), numeric, places=9)
        for u in (0.0, 0.1, 0.5, 0.9, 1.0):
            yy = float(prof.y_from_cumulative(0.01, 0.19, u))
            frac = prof.alpha_integral(0.01, yy) / prof.alpha_integral(0.01, 0.19)
            self.assertAlmostEqual(float(frac), u, places=12)

    def test_parcel_count_for_paper_values(self):
        prof = mc.FreeFallProfile(H, 0.24, 0.58, 9.81)
        n = mc.profile_parcel_count(prof, W, D, 1447)
        self.assertAlmostEqual(n, 2950.54, delta=0.05)


class BadArguments(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="test_make_curtain_bad_")
        self.out = os.path.join(self.tmp, "x.data")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assertFails(self, *args, message):
        proc = run(*args)
        self.assertNotEqual(proc.returncode, 0, proc.stdout)
        self.assertIn(message, proc.stderr)
        self.assertFalse(os.path.exists(self.out))

    def test_missing_parcels(self):
        self.assertFails("--out", self.out, message="--parcels")

    def test_not_a_number(self):
        self.assertFails("--parcels", "many", "--out", self.out, message="--parcels")

    def test_zero_parcels(self):
        self.assertFails("--parcels", 0, "--out", self.out, message="--parcels 0")

    def test_too_dense(self):
        self.assertFails("--parcels", 5000, "--out", self.out, message="too dense")

    def test_alpha_order(self):
        self.assertFails("--parcels", 100, "--out", self.out, "--alpha-top", 0.2,
                         message="alpha_bottom < alpha_top")

    def test_negative_diameter(self):
        self.assertFails("--parcels", 100, "--out", self.out, "--diameter", -1,
                         message="--diameter")

    def test_values_that_used_to_crash_or_pass(self):
        # Each gave a Python traceback (a ValueError, ZeroDivisionError after the file was
        # written, a MemoryError) or an 'inf' density in the data file.
        for args, message in [(("--seed", -1), "--seed -1"), (("--g", "inf"), "--g inf"),
                              (("--nz", "inf"), "--nz inf"), (("--density", "inf"), "--density inf"),
                              (("--density", "1e400"), "--density inf"),
                              (("--diameter", "1e-200"), "--diameter 1e-200")]:
            with self.subTest(args=args):
                self.assertFails("--parcels", 100, "--out", self.out, *args, message=message)
        self.assertFails("--parcels", 10**12, "--out", self.out, message="--parcels 1000000000000")

    def test_curtain_outside_box(self):
        self.assertFails("--parcels", 100, "--out", self.out, "--box", -1, 1, 0, 0.1, -1e-3, 1e-3,
                         message="not inside --box")

    def test_z_range_without_zero(self):
        self.assertFails("--parcels", 100, "--out", self.out, "--box", -1, 1, 0, 0.2, 1e-3, 2e-3,
                         message="zlo")

    def test_unwritable_output(self):
        proc = run("--parcels", 10, "--out", os.path.join(self.tmp, "no", "such", "dir.data"))
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("--out", proc.stderr)


if __name__ == "__main__":
    unittest.main()
