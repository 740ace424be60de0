"""The reduced shock / particle-curtain scene: cases/shock_curtain with a 0.8 m tube and 1000
parcels carrying the same particle volume as the paper's (docs/validation/curtain_profiles.md). Shared by
the checks of tests/validation/."""
import os
import subprocess

from cfddem_outputs import read_csv, read_summary

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases", "shock_curtain", "shock_curtain.toml")
PARCELS = 1000
NZ = 1447.0 * 2950.5 / PARCELS
P_AMBIENT = 101325.0
T_PARTICLES = 293.0


def make_curtain(out):
    """Writes the seeded curtain's LIGGGHTS data file into directory `out`; returns its path."""
    data = os.path.join(out, "curtain.data")
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_curtain.py"), "--parcels",
                    str(PARCELS), "--nz", str(NZ), "--box", "-0.4", "0.4", "0", "0.2", "-0.0005", "0.0005",
                    "--out", data], check=True, capture_output=True)
    return data


def command(build, data, out, t_end, settings=()):
    """The cfddem command line of the reduced scene to t_end after impact, plus `settings`."""
    base = ["grid.nx=200", "grid.x_min=-0.4", "grid.x_max=0.4", "initial.x_shock=-0.35",
            f"dem.variables.data_file={data}", f"dem.variables.nz={NZ}", f"time.t_end_after_impact={t_end}",
            "probes.P1=[-0.3, 0.2]", "probes.P2=[0.3, 0.2]", "probes.bottom=[0.1, 0.0]",
            "probes.top=[0.1, 0.2]", "output.field_times_after_impact=[]", "output.progress_interval=1000.0",
            # particles.csv at every gas step, so that its last line is the end of the run
            "dem.particle_interval=0"]
    line = [os.path.join(build, "cfddem"), CASE, "--out", out]
    for setting in base + list(settings):
        line += ["--set", setting]
    return line


def run(build, data, out, t_end, settings=()):
    """Runs the scene; returns (summary, probes, particles) or exits with the run's output."""
    result = subprocess.run(command(build, data, out, t_end, settings), capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"FAIL: {' '.join(settings) or 'the reduced scene'} exited "
                         f"{result.returncode}:\n{result.stdout}{result.stderr}")
    return (read_summary(out), read_csv(os.path.join(out, "probes.csv")),
            read_csv(os.path.join(out, "particles.csv")))
