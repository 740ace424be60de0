#!/usr/bin/env python3
"""docs/outputs.md against the files a run writes.

One coupled run that writes every documented file (the smallest coupled case with an impact
time, a row history and LIGGGHTS dumps). Then:
1. each file of the table exists, and the CSV headers the table gives (`a,b,c`, with NAME_*
   expanded for each probe) are the files' own, in order; the XDMF names the fields given;
2. the keys of summary.json (and of its wall_seconds_by_phase) are exactly the ones its section
   documents, with `{a,b}` and `<side>` expanded: none undocumented, none documented and missing;
3. code_version is what `cfddem --version` prints, case_file and overrides what the run was given,
   and summary.json stays UTF-8 when a --set value is not.

usage: check_outputs_doc.py --cfddem EXE --root REPO --workdir DIR
"""

import glob
import itertools
import json
import os
import pathlib
import re
import subprocess
import sys

from cfddem_run import repository_check_arguments
from verdict import verdict

CASE = "cases/coupled_small/coupled_small.toml"
SETTINGS = ["initial.impact_x=0.0", "output.row_history_y=0.01", "dem.dump_interval=1e-4"]
SIDES = ("x_min", "x_max", "y_min", "y_max")
# Backticked words of the summary section that are values or symbols of the text, not keys.
NOT_KEYS = {"completed", "unknown", "impact_x", "f_gp", "s_gp", "q_gp"}


def expand(token):
    """`gas_{mass,energy}_{start,end}` -> the four names; `<side>` -> the four sides."""
    token = token.replace("<side>", "{" + ",".join(SIDES) + "}")
    parts = re.split(r"\{([^}]*)\}", token)
    choices = [[p] if k % 2 == 0 else p.split(",") for k, p in enumerate(parts)]
    return {"".join(c) for c in itertools.product(*choices)}


def documented_summary_keys(reference):
    section = reference.split("## summary.json", 1)[1]
    keys = set()
    for token in re.findall(r"`([^`]+)`", section):
        for name in re.split(r",\s*(?![^{]*\})", token):  # not the commas inside {}
            # (an example commit, such as a0c5a9a4e0f4, is no key)
            keys.update(key for key in expand(name) if re.fullmatch(r"[a-z][a-z0-9_]*", key)
                        and not re.fullmatch(r"[0-9a-f]{7,}", key))
    return keys - NOT_KEYS


def file_rows(reference):
    """{file name: its row's text} of the files table."""
    rows = {}
    for first, rest in re.findall(r"^\| (`[^|]+`) \| (.+) \|$", reference, re.M):
        for name in re.findall(r"`([^`]+)`", first):
            rows[name] = rest
    return rows


def header_of(row):
    """The first backticked comma list of a row: the documented header."""
    for token in re.findall(r"`([^`]+)`", row):
        if "," in token and " " not in token:
            return token.split(",")
    return None


def main():
    cfddem, root, workdir = repository_check_arguments()
    out = workdir / "out"
    command = [cfddem, str(root / CASE), "--out", str(out)]
    for setting in SETTINGS:
        command += ["--set", setting]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        print(result.stdout[-2000:], result.stderr[-2000:])
        print("FAIL: the run did not complete")
        return 1
    reference = (root / "docs" / "outputs.md").read_text()
    failures = []

    rows = file_rows(reference)
    with open(root / CASE) as f:
        probes = re.findall(r"^(\w+) = \[", f.read().split("[probes]", 1)[1], re.M)
    for name, row in rows.items():
        pattern = re.sub(r"N+", lambda m: "[0-9]" * len(m.group(0)), name)
        found = sorted(glob.glob(str(out / pattern)))
        if not found:
            failures.append(f"documented file '{name}' was not written")
            continue
        header = header_of(row)
        if header is None or not name.endswith(".csv") or name == "row_history.csv":
            continue
        if name == "probes.csv":
            columns = [c for c in header if c != "t" and c.startswith("NAME_")]
            header = ["t"] + [p + c[len("NAME"):] for p in probes for c in columns]
        with open(found[0]) as f:
            written = f.readline().strip().split(",")
        if written != header:
            failures.append(f"{name}: header {written}, documented {header}")
    with open(out / "row_history.csv") as f:
        x_line, t_line = f.readline().split(","), f.readline().split(",")
    if x_line[0] != "x" or len(t_line) != len(x_line) or float(t_line[0]) != 0.0:
        failures.append("row_history.csv: not 'x,<x_0>,...' then 't,<p_0>,...' (t = 0 first)")
    fields = header_of(rows["fields.xdmf"])
    xdmf = (out / "fields.xdmf").read_text()
    named = set(re.findall(r'<Attribute Name="(\w+)"', xdmf))
    if set(fields) != named:
        failures.append(f"fields.xdmf names the fields {sorted(named)}, documented {fields}")

    summary = json.loads((out / "summary.json").read_text())
    written = set(summary) | set(summary["wall_seconds_by_phase"])
    documented = documented_summary_keys(reference)
    for key in sorted(written - documented):
        failures.append(f"summary.json key '{key}' is not documented")
    for key in sorted(documented - written):
        failures.append(f"documented summary.json key '{key}' was not written")

    # What the run was made from (outputs.md): the version --version prints, the case, the --sets.
    version = subprocess.run([cfddem, "--version"], capture_output=True, text=True).stdout
    if not re.fullmatch(r"cfddem ([0-9a-f]{7,}(-dirty)?|unknown)\n", version):
        failures.append(f"cfddem --version printed {version!r}")
    elif summary.get("code_version") != version.split()[1]:
        failures.append(f"code_version {summary.get('code_version')!r}, --version {version!r}")
    if pathlib.Path(summary.get("case_file", "")).resolve() != root / CASE:
        failures.append(f"case_file {summary.get('case_file')!r}, run with {root / CASE}")
    if summary.get("overrides") != SETTINGS:
        failures.append(f"overrides {summary.get('overrides')!r}, run with {SETTINGS}")

    # summary.json is JSON (UTF-8) also when an input is not UTF-8: a --set value with a stray
    # byte (here an output.dir that --out overrides) was written raw, and json.load failed.
    stray = os.fsdecode(b"output.dir=a\xffb\xe2\x82\xac")
    odd = workdir / "odd"
    subprocess.run([cfddem, str(root / "cases/riemann/sod.toml"), "--out", str(odd),
                    "--set", stray], cwd=workdir, capture_output=True, timeout=60)
    try:
        overrides = json.loads((odd / "summary.json").read_bytes().decode("utf-8"))["overrides"]
        if overrides != ["output.dir=a\ufffdb\u20ac"]:
            failures.append(f"a --set that is not UTF-8 recorded as {overrides!r}")
    except (OSError, ValueError) as error:
        failures.append(f"summary.json of a run with a --set that is not UTF-8: {error}")

    print(f"{len(rows)} files and {len(documented)} summary keys checked")
    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
