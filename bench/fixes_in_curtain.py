#!/usr/bin/python3
"""Cost of the three gas fixes in the validation scene's own curtain: LIGGGHTS (build/liggghts_cfddem)
runs the dense falling curtain of the shock-curtain scene (scripts/make_curtain.py; 3045 parcels
24 mm wide and 30000 parcels 0.24 m wide, the same packing), its walls, Table 1 contacts, gravity
and DEM step (as cases/shock_curtain/in.curtain), without gas fixes and with gas/drag,
gas/pressure_gradient and gas/heat/gunn on a prescribed post-shock gas at rest relative to the
tube (u = 0, so the parcels keep falling as without gas), refreshed every N steps. The two are run
alternately, PAIRS times per N, each run PARCEL_STEPS / parcels steps (the same work for both
curtains); the cost is the median of the paired time ratios minus 1, from LIGGGHTS' own "Loop
time" (separate processes: on a shared machine the pairs scatter, hence several).

usage: bench/fixes_in_curtain.py BUILD_DIR [--pairs 7] [--parcel-steps 6e7] [--every 1 3 100]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The contact, wall, gravity and timestep set-up of cases/shock_curtain/in.curtain (its default
# hooke_stiffness branch); the gas is prescribed instead of the coupling's external field.
SCRIPT = """units si
atom_style granular
atom_modify map array
dimension 2
boundary f f p
newton off
communicate single vel yes
read_data {data}
neighbor 0.0005 bin
neigh_modify delay 0 binsize 0.0014
fix m1 all property/global kn peratomtypepair 1 1.0e5
fix m2 all property/global kt peratomtypepair 1 1.0e4
fix m3 all property/global gamman_abs peratomtypepair 1 4.34e-2
fix m4 all property/global gammat_abs peratomtypepair 1 1.46e-2
fix m5 all property/global coefficientFriction peratomtypepair 1 0.6
pair_style gran model hooke/stiffness tangential history absolute_damping on
pair_coeff * *
fix floor all wall/gran model hooke/stiffness tangential history primitive type 1 yplane 0.0 absolute_damping on
fix ceiling all wall/gran model hooke/stiffness tangential history primitive type 1 yplane 0.2 absolute_damping on
timestep 4e-7
variable msphere equal 2460*4/3*PI*(0.00045)^3
set group all mass ${{msphere}}
fix gravi all gravity 9.81 vector 0 -1 0
{gas_fixes}
fix integr all nve/sphere
fix e2d all enforce2d
thermo 1000000
run 100
run {steps}
"""
GAS_FIXES = """fix gas all gas/field/prescribed u 0 0 0 p 308900 T 419 nz 1447
fix drag all gas/drag gas every {every}
fix pgrad all gas/pressure_gradient gas every {every}
fix heat all gas/heat/gunn gas cp 840 T0 293 every {every}"""


def loop_seconds(build, script):
    """LIGGGHTS' Loop time of the script's last run."""
    result = subprocess.run([os.path.join(build, "liggghts_cfddem"), "-in", script, "-log", "none",
                             "-echo", "none"], capture_output=True, text=True)
    times = re.findall(r"Loop time of ([0-9.eE+-]+)", result.stdout)
    if result.returncode != 0 or not times:
        sys.exit(f"fixes_in_curtain: {script} failed (exit {result.returncode}):\n"
                 f"{result.stdout[-2000:]}\n{result.stderr[-2000:]}")
    return float(times[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("--pairs", type=int, default=7)
    parser.add_argument("--parcel-steps", type=float, default=6e7)
    parser.add_argument("--every", type=int, nargs="+", default=[1, 3, 100])
    args = parser.parse_args()
    if not os.path.exists(os.path.join(args.build, "liggghts_cfddem")):
        sys.exit(f"fixes_in_curtain: {args.build}/liggghts_cfddem not found (make -C BUILD_DIR)")
    if args.pairs < 1 or not args.parcel_steps > 0 or min(args.every) < 1:
        sys.exit("fixes_in_curtain: --pairs, --parcel-steps and --every must be positive")
    print("| parcels | every | no gas fix | with the fixes | cost (median of the pairs, range) |")
    print("| --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for parcels, width in ((3045, 0.024), (30000, 0.24)):
            data = os.path.join(tmp, f"curtain_{parcels}.data")
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_curtain.py"),
                            "--parcels", str(parcels), "--width", str(width), "--seed", "1",
                            "--out", data], check=True, capture_output=True)
            steps = max(1, round(args.parcel_steps / parcels))
            bare = os.path.join(tmp, f"bare_{parcels}.in")
            with open(bare, "w") as f:
                f.write(SCRIPT.format(data=data, gas_fixes="", steps=steps))
            for every in args.every:
                with_fixes = os.path.join(tmp, f"fixes_{parcels}_{every}.in")
                with open(with_fixes, "w") as f:
                    f.write(SCRIPT.format(data=data, gas_fixes=GAS_FIXES.format(every=every),
                                          steps=steps))
                ratios, t_bare, t_fixes = [], 0.0, 0.0
                for _ in range(args.pairs):
                    a, b = loop_seconds(args.build, bare), loop_seconds(args.build, with_fixes)
                    ratios.append(b / a)
                    t_bare += a
                    t_fixes += b
                work = parcels * steps * args.pairs
                print(f"| {parcels} | {every} | {work / t_bare / 1e6:.1f} M parcel-steps/s | "
                      f"{work / t_fixes / 1e6:.1f} M/s | {100 * (statistics.median(ratios) - 1):.0f} % "
                      f"({100 * (min(ratios) - 1):.0f}–{100 * (max(ratios) - 1):.0f}) |", flush=True)


if __name__ == "__main__":
    main()
