#!/usr/bin/env python3
"""docs/case_file.md against what cfddem reads.

1. Every key of the reference table (its first column; SIDE expanded to the four sides) is read
   by cfddem: given a value of the wrong type with --set (an array of an empty array, which no
   key takes), the run stops with exit 1 and a message naming the key, not "unknown key" (with
   what the key needs besides, e.g. boundary.x_min.state with type = "inflow").
2. Every dotted key the sources read by its literal name (get_*("a.b"), has("a.b"), ...) appears
   in the reference.

usage: check_case_file_doc.py --cfddem EXE --root REPO --workdir DIR
"""

import re
import subprocess
import sys

from cfddem_run import repository_check_arguments
from verdict import verdict

GAS_ONLY_CASE = "cases/riemann/sod.toml"
COUPLED_CASE = "cases/coupled_small/coupled_small.toml"
# Keys read only in a coupled run or with an initial shock.
COUPLED_PREFIXES = ("dem.", "initial.impact_x", "time.t_end_after_impact", "initial.ambient",
                    "initial.mach", "initial.x_shock", "output.field_times_after_impact")
WRONG_TYPE = "[[]]"
SIDES = ("x_min", "x_max", "y_min", "y_max")


def context(key):
    """What else a key needs set to be read."""
    parts = key.split(".")
    if key == "output.row_history_interval":
        return ["--set", "output.row_history_y=0.0"]
    if key == "initial.state":
        return ["--set", "initial.type=uniform"]
    if parts[0] == "boundary" and parts[2] == "state":
        return ["--set", f"boundary.{parts[1]}.type=inflow"]
    if parts[0] == "boundary" and parts[2] != "type":
        others = {"mach": 1.66, "p_ambient": 101325.0, "T_ambient": 293.0}
        others.pop(parts[2])
        return ["--set", f"boundary.{parts[1]}.type=shock_inflow"] + [
            a for name, value in others.items() for a in ("--set", f"boundary.{parts[1]}.{name}={value}")]
    return []


def case_of(key):
    """A gas-only Riemann case; the coupled one (2-D, an initial shock) for [dem], the initial
    shock's keys and the boundaries (a 1-D run refuses inflow on its y sides)."""
    coupled = key.startswith(COUPLED_PREFIXES) or key.startswith("boundary.")
    return COUPLED_CASE if coupled else GAS_ONLY_CASE


def documented_keys(reference):
    keys = set()
    for row in re.findall(r"^\| (.+?) \|", reference, re.M):
        for token in re.findall(r"`([^`]+)`", row):
            for side in SIDES if "SIDE" in token else ("",):
                key = token.replace("SIDE", side)
                # shock_inflow is for the x sides only (the table says so).
                if side.startswith("y") and key.endswith(("mach", "p_ambient", "T_ambient")):
                    continue
                if re.fullmatch(r"[a-z_]+(\.[A-Za-z_]+)+", key):
                    keys.add(key)
    return keys


def keys_read_by_name(root):
    pattern = re.compile(r'\b(?:get_\w+|has|fail)\("([a-z_]+(?:\.[a-z_]+)+)"')
    keys = set()
    for folder in ("cfd", "coupling", "driver"):
        for source in (root / folder).rglob("*.[ch]pp"):
            keys.update(pattern.findall(source.read_text()))
    return keys


def main():
    cfddem, root, workdir = repository_check_arguments()
    reference = (root / "docs" / "case_file.md").read_text()
    documented = documented_keys(reference)
    failures = []
    if len(documented) < 40:
        failures.append(f"only {len(documented)} keys found in the table: has its format changed?")

    for key in sorted(documented):
        case = case_of(key)
        command = [cfddem, str(root / case), "--out", str(workdir / "out"),
                   "--set", f"{key}={WRONG_TYPE}"] + context(key)
        result = subprocess.run(command, cwd=workdir, capture_output=True, text=True,
                                errors="replace", timeout=60)
        output = result.stdout + result.stderr
        if result.returncode != 1 or key not in output or f"unknown key '{key}" in output:
            last = output.strip().splitlines()[-1:] or ["(no output)"]
            failures.append(f"documented key '{key}' ({case}): exit {result.returncode}, {last[0]}")

    for key in sorted(keys_read_by_name(root)):
        if key.rstrip(".") not in documented and f"`{key.rstrip('.')}" not in reference:
            failures.append(f"key '{key}' is read by the sources but not in docs/case_file.md")

    print(f"{len(documented)} documented keys tried")
    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
