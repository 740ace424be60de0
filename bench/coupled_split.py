#!/usr/bin/python3
"""Time split of coupled steps (gas / DEM / coupling / output) for the shock-curtain scene with
3000 and 30000 parcels on grids of 2.5e4 and 1e5 cells, from each run's summary.json.

usage: bench/coupled_split.py BUILD_DIR [--after-impact SECONDS] [--np N]
The 30000-parcel curtain is 10x wider (0.24 m) so that it has the same packing. Runs from just
before impact for the given time (default 0.5 ms), so that drag, heat and contacts are all active."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "shock_curtain", "shock_curtain.toml")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("--after-impact", type=float, default=5e-4)
    parser.add_argument("--np", type=int, default=1)
    args = parser.parse_args()
    if not os.path.exists(os.path.join(args.build, "cfddem")):
        sys.exit(f"coupled_split: {os.path.join(args.build, 'cfddem')} not found (build first: "
                 "make -C BUILD_DIR)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for parcels, width in ((3000, 0.024), (30000, 0.24)):
            data = os.path.join(tmp, f"curtain_{parcels}.data")
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_curtain.py"), "--parcels",
                            str(parcels), "--width", str(width), "--out", data], check=True, capture_output=True)
            for nx, ny in ((500, 50), (1000, 100)):
                out = os.path.join(tmp, f"run_{parcels}_{nx}")
                command = [os.path.join(args.build, "cfddem"), CASE, "--out", out,
                           "--set", f"grid.nx={nx}", "--set", f"grid.ny={ny}",
                           "--set", f"dem.variables.data_file={data}",
                           "--set", "initial.x_shock=-0.02",  # impact after ~35 us
                           "--set", f"time.t_end_after_impact={args.after_impact}",
                           "--set", "output.field_times_after_impact=[]", "--set", "output.row_history_interval=1e-4",
                           "--set", "output.probe_interval=1e-5", "--set", "output.progress_interval=1000.0",
                           "--set", "probes.P1=[-0.01, 0.2]"]
                if args.np > 1:
                    command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(args.np)] + command
                result = subprocess.run(command, capture_output=True, text=True)
                if result.returncode != 0:
                    sys.exit(result.stdout + result.stderr)
                with open(os.path.join(out, "summary.json")) as f:
                    s = json.load(f)
                phases = s["wall_seconds_by_phase"]
                total = phases["gas"] + phases["dem"] + phases["coupling"] + phases["output"]
                rows.append((parcels, nx * ny, s["cfd_steps"], s["dem_steps"], phases["gas"], phases["dem"],
                             phases["coupling"], phases["output"], total, s["cell_updates_per_second"],
                             s["parcel_steps_per_second"]))
    print(f"{'parcels':>8} {'cells':>7} {'gas steps':>9} {'DEM steps':>9} {'gas s':>7} {'DEM s':>7} "
          f"{'coupl. s':>8} {'output s':>8} {'coupling %':>10} {'cell-upd/s':>11} {'parcel-st/s':>11}")
    for r in rows:
        print(f"{r[0]:>8} {r[1]:>7} {r[2]:>9} {r[3]:>9} {r[4]:>7.2f} {r[5]:>7.2f} {r[6]:>8.2f} {r[7]:>8.2f} "
              f"{100 * r[6] / r[8]:>9.1f}% {r[9]:>11.3e} {r[10]:>11.3e}")


if __name__ == "__main__":
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    main()
