#!/usr/bin/python3
"""docs/tutorial.md runs as written: each ```sh block (not those marked `sh notest`), in order,
with bash -e in a fresh directory that holds the repository's cases/ and scripts/ and the build as
build/, with Debian's python3 first on PATH. Then the figures the page quotes are checked
against what the runs wrote, so that the text cannot drift from the code.

usage: test_tutorial.py REPO BUILD_DIR
"""
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile


def blocks(page):
    """The shell blocks the test runs, in order."""
    return re.findall(r"^```sh\n(.*?)^```", page, re.S | re.M)


def main():
    repo, build = (pathlib.Path(a).resolve() for a in sys.argv[1:3])
    page = (repo / "docs" / "tutorial.md").read_text()
    commands = blocks(page)
    if len(commands) < 5:
        print(f"FAIL: only {len(commands)} runnable blocks found in docs/tutorial.md")
        return 1
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        for name, target in (("cases", repo / "cases"), ("scripts", repo / "scripts"),
                             ("build", build)):
            (work / name).symlink_to(target)
        env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
        outputs = []
        for k, block in enumerate(commands):
            result = subprocess.run(["bash", "-e", "-c", block], cwd=work, env=env,
                                    capture_output=True, text=True, errors="replace", timeout=300)
            outputs.append(result.stdout)
            if result.returncode != 0:
                failures.append(f"block {k + 1} exited with {result.returncode}:\n{block}\n"
                                f"{result.stdout[-1500:]}{result.stderr[-1500:]}")
        if not failures:
            failures += check_quoted_figures(page, work, outputs)
    for failure in failures:
        print("FAIL:", failure)
    print(f"{len(commands)} blocks run; {len(failures)} failures")
    return 1 if failures else 0


def check_quoted_figures(page, work, outputs):
    """What the page says of the runs, against the runs."""
    failures = []

    def expect(condition, what):
        if not condition:
            failures.append(what)

    runs = work / "runs"
    for name in ("probes.csv", "final_centerline.csv", "fields.xdmf", "summary.json",
                 "probes_pressure.png", "centerline.png"):
        expect((runs / "sod" / name).is_file(), f"runs/sod/{name} not written")
    difference = re.search(r"differ\s+by ([0-9.]+) kg/m³", page)
    expect(difference and f"largest density difference: {difference.group(1)} kg/m^3"
           in outputs[1], f"section 2: the page's difference is not what block 2 printed: "
           f"{outputs[1]!r}")
    expect("'numerics.flux=hllc', 'numerics.limiter=van_leer'" in outputs[2],
           f"section 2: overrides printed as {outputs[2]!r}")
    log = (runs / "single_parcel.log").read_text()
    last = [line.split() for line in log.splitlines() if re.match(r"\s+2000\s", line)]
    expect(last, "section 3: no thermo line of step 2000 in runs/single_parcel.log")
    if last:
        vx, temperature, re_p = float(last[-1][2]), float(last[-1][3]), float(last[-1][5])
        expect("moves at 7.98 m/s" in page and round(vx, 2) == 7.98, f"section 3: vx = {vx}")
        expect("to 293.5 K" in page and round(temperature, 1) == 293.5,
               f"section 3: T_p = {temperature}")
        expect("Re ≈ 28800" in page and abs(re_p - 28800) < 50, f"section 3: Re = {re_p}")
    summary = json.loads((runs / "small" / "summary.json").read_text())
    expect(summary["status"] == "completed", f"section 4: status {summary['status']}")
    expect(f"Here {summary['parcels_start']} parcels take {summary['dem_steps']} DEM steps" in page,
           f"section 4: {summary['parcels_start']} parcels and {summary['dem_steps']} DEM steps "
           "are not what the page says")
    variables = set(re.findall(r"^variable\s+(\w+)\s+index",
                               (work / "cases/shock_curtain/in.curtain").read_text(), re.M))
    listed = re.search(r"`cases/shock_curtain/in.curtain`: (.*?)\.\n", page, re.S)
    named = set(re.findall(r"`(\w+)`", listed.group(1))) if listed else set()
    expect(named == variables - {"data_file", "nz"},
           f"section 5: the page lists {sorted(named)}, in.curtain has {sorted(variables)}")
    return failures


if __name__ == "__main__":
    sys.exit(main())
