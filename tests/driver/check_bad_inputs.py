#!/usr/bin/env python3
"""Table of bad inputs for cfddem: each must stop with exit code 1 and a message that names the
key (or the file, option or probe) at fault. The unedited base case must run (exit 0), so every
failure below is caused by its edit alone.

usage: check_bad_inputs.py --cfddem EXE --mpiexec MPIEXEC --workdir DIR
"""

import argparse
import concurrent.futures
import json
import os
import re
import resource
import subprocess
import sys

from cfddem_run import fresh_directory, on_ranks, run_with_limit
from verdict import verdict

TIMEOUT_SECONDS = 60

BASE_CASE = """\
[grid]
nx = 20
x_min = 0.0
x_max = 1.0

[gas]
model = "calorically_perfect"
gamma = 1.4
R = 1.0

[numerics]
flux = "slau2"
reconstruction = "muscl"
limiter = "minmod"
kappa = 0.3333333333333333
cfl = 0.5

[boundary.x_min]
type = "outflow"
[boundary.x_max]
type = "outflow"

[initial]
type = "riemann"
x_split = 0.5
left = { rho = 1.0, p = 1.0 }
right = { rho = 0.125, p = 0.1 }

[time]
t_end = 0.01

[probes]
middle = [0.5, 0.0]
"""


def replace(old, new):
    def edit(text):
        if old not in text:
            raise RuntimeError(f"edit: {old!r} not in the base case")
        return text.replace(old, new, 1)
    return edit


def append(extra):
    return lambda text: text + extra


def table_as_value(table, entry):
    """Replaces the base case's [table] by the top-level `entry` (a table written as a value)."""
    def edit(text):
        block = re.search(rf"^\[{table}\]\n(?:[^\[\n].*\n)*\n?", text, re.MULTILINE)
        if block is None:
            raise RuntimeError(f"edit: no [{table}] in the base case")
        return entry + "\n" + text.replace(block.group(0), "", 1)
    return edit


def thermally_perfect(text):
    """The base case in thermally perfect air, with states inside its range (200-6000 K)."""
    for old, new in [('model = "calorically_perfect"\ngamma = 1.4\nR = 1.0', 'model = "thermally_perfect"'),
                     ("left = { rho = 1.0, p = 1.0 }", "left = { p = 1.0e5, T = 300.0 }"),
                     ("right = { rho = 0.125, p = 0.1 }", "right = { p = 1.0e4, T = 300.0 }")]:
        text = replace(old, new)(text)
    return text


# The smallest coupled case, for the keys of [dem].
COUPLED_CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases",
                            "coupled_small", "coupled_small.toml")

# name, edit of the case text (None: unchanged), extra command-line arguments (the case path is
# CASE), MPI ranks, substrings the message must contain. Expected exit code 1 throughout.
CASE = "@CASE@"
BAD_INPUTS = [
    ("unknown key", replace("cfl = 0.5", "cfl = 0.5\nflx = \"hllc\""), [CASE], 1,
     ["case.toml", "unknown key 'numerics.flx'"]),
    # No key of [output] is read (all have defaults): the message must still name the misspelt key.
    ("misspelt key in an optional table", append("[output]\nprobe_intervall = 1e-3\n"), [CASE], 1,
     ["unknown key 'output.probe_intervall'"]),
    ("unknown top-level table", append("[numerix]\ncfl = 0.4\n"), [CASE], 1,
     ["unknown key 'numerix'"]),
    ("wrong type: string for an integer", replace("nx = 20", "nx = \"20\""), [CASE], 1,
     ["case.toml", "key 'grid.nx'", "expected an integer, got string"]),
    ("wrong type: float for an integer", replace("nx = 20", "nx = 20.5"), [CASE], 1,
     ["key 'grid.nx'", "expected an integer"]),
    ("wrong type: string for a number", replace("t_end = 0.01", "t_end = \"soon\""), [CASE], 1,
     ["key 'time.t_end'", "expected a number"]),
    ("missing required grid.nx", replace("nx = 20\n", ""), [CASE], 1,
     ["key 'grid.nx'", "missing"]),
    ("missing required time.t_end", replace("t_end = 0.01\n", ""), [CASE], 1,
     ["key 'time.t_end'", "missing"]),
    ("missing initial state", replace("right = { rho = 0.125, p = 0.1 }\n", ""), [CASE], 1,
     ["key 'initial.right'", "missing"]),
    ("cfl = 0", replace("cfl = 0.5", "cfl = 0.0"), [CASE], 1, ["key 'numerics.cfl'"]),
    ("cfl < 0", replace("cfl = 0.5", "cfl = -0.3"), [CASE], 1, ["key 'numerics.cfl'"]),
    ("cfl > 1", replace("cfl = 0.5", "cfl = 1.5"), [CASE], 1, ["key 'numerics.cfl'"]),
    ("nx = 0", replace("nx = 20", "nx = 0"), [CASE], 1, ["key 'grid.nx'", "must be in [2, 2^31)"]),
    ("nx < 0", replace("nx = 20", "nx = -4"), [CASE], 1, ["key 'grid.nx'"]),
    ("x_max <= x_min", replace("x_max = 1.0", "x_max = 0.0"), [CASE], 1, ["key 'grid.x_max'"]),
    ("unknown flux name", replace("flux = \"slau2\"", "flux = \"roe\""), [CASE], 1,
     ["key 'numerics.flux'", "'roe'", "slau2, hllc, rusanov"]),
    ("unknown limiter", replace("limiter = \"minmod\"", "limiter = \"superbee\""), [CASE], 1,
     ["key 'numerics.limiter'", "'superbee'"]),
    ("unknown time integrator", replace("cfl = 0.5", "cfl = 0.5\ntime_integrator = \"rk4\""),
     [CASE], 1, ["key 'numerics.time_integrator'", "'rk4'"]),
    ("kappa = 1", replace("kappa = 0.3333333333333333", "kappa = 1.0"), [CASE], 1,
     ["key 'numerics.kappa'"]),
    ("unknown gas model", replace("model = \"calorically_perfect\"", "model = \"ideal\""), [CASE], 1,
     ["key 'gas.model'", "'ideal'"]),
    ("gamma <= 1", replace("gamma = 1.4", "gamma = 1.0"), [CASE], 1, ["key 'gas.gamma'"]),
    ("R <= 0", replace("R = 1.0", "R = -287.0"), [CASE], 1, ["key 'gas.R'"]),
    ("gamma given to thermally perfect air",
     replace("model = \"calorically_perfect\"", "model = \"thermally_perfect\""), [CASE], 1,
     ["key 'gas.gamma'", "calorically perfect"]),
    ("bad boundary type", replace("[boundary.x_min]\ntype = \"outflow\"",
                                  "[boundary.x_min]\ntype = \"slip\""), [CASE], 1,
     ["key 'boundary.x_min.type'", "'slip'"]),
    ("periodic on one side only", replace("[boundary.x_min]\ntype = \"outflow\"",
                                          "[boundary.x_min]\ntype = \"periodic\""), [CASE], 1,
     ["key 'boundary.x_max.type'", "periodic"]),
    ("inflow without a state", replace("[boundary.x_min]\ntype = \"outflow\"",
                                       "[boundary.x_min]\ntype = \"inflow\""), [CASE], 1,
     ["key 'boundary.x_min.state'", "missing"]),
    ("shock_inflow with Mach <= 1",
     replace("[boundary.x_min]\ntype = \"outflow\"",
             "[boundary.x_min]\ntype = \"shock_inflow\"\nmach = 0.9\np_ambient = 1.0\n"
             "T_ambient = 1.0"), [CASE], 1, ["key 'boundary.x_min.mach'", "Mach > 1"]),
    ("state with rho, p and T", replace("left = { rho = 1.0, p = 1.0 }",
                                        "left = { rho = 1.0, p = 1.0, T = 1.0 }"), [CASE], 1,
     ["key 'initial.left'", "exactly two of rho, p and T"]),
    ("negative pressure in a state", replace("right = { rho = 0.125, p = 0.1 }",
                                             "right = { rho = 0.125, p = -0.1 }"), [CASE], 1,
     ["key 'initial.right.p'", "> 0"]),
    # A table written as a plain value used to be ignored: its keys took their defaults.
    ("a table as a string: gas", table_as_value("gas", 'gas = "thermally_perfect"'), [CASE], 1,
     ["case.toml", "key 'gas'", "expected a table ([gas] ...), got string"]),
    ("a table as a string: numerics", table_as_value("numerics", 'numerics = "hllc"'), [CASE], 1,
     ["key 'numerics'", "expected a table"]),
    ("a boundary side as a string", replace("[boundary.x_min]\ntype = \"outflow\"",
                                            "[boundary]\nx_min = \"outflow\""), [CASE], 1,
     ["key 'boundary.x_min'", "expected a table"]),
    ("--set of a table to a string", None, [CASE, "--set", "boundary.x_max=periodic"], 1,
     ["key 'boundary.x_max'", "expected a table"]),
    ("unknown key in a state table", replace("right = { rho = 0.125, p = 0.1 }",
                                             "right = { rho = 0.125, p = 0.1, w = 3.0 }"), [CASE], 1,
     ["unknown key 'initial.right.w'"]),
    # cfd/gas_model.hpp: beyond 6000 K cp(T) is extrapolated (cv < 0 near 9950 K). These ran.
    ("thermally perfect state at 12000 K", thermally_perfect,
     [CASE, "--set", "initial.left={ p = 1.0e5, T = 12000.0 }"], 1,
     ["key 'initial.left'", "T = 12000 K", "range 200-6000 K"]),
    ("thermally perfect post-shock state beyond range", thermally_perfect,
     [CASE, "--set", "boundary.x_min.type=shock_inflow", "--set", "boundary.x_min.mach=14",
      "--set", "boundary.x_min.p_ambient=1.0e5", "--set", "boundary.x_min.T_ambient=300.0"], 1,
     ["key 'boundary.x_min.mach'", "post-shock T", "range 200-6000 K"]),
    ("thermally perfect initial shock beyond range", thermally_perfect,
     [CASE, "--set", "initial={ type = \"shock\", mach = 14, x_shock = 0.5, "
                     "ambient = { p = 1.0e5, T = 300.0 } }"], 1,
     ["key 'initial.mach'", "post-shock T", "range 200-6000 K"]),
    # Beyond Mach ~ 15 the iteration itself failed ("did not converge, last density ratio 3e14"):
    # the post-shock T runs into the extrapolated cp there. It now says so, and from which Mach.
    ("thermally perfect shock far beyond range", thermally_perfect,
     [CASE, "--set", "boundary.x_min.type=shock_inflow", "--set", "boundary.x_min.mach=15",
      "--set", "boundary.x_min.p_ambient=1.0e5", "--set", "boundary.x_min.T_ambient=300.0"], 1,
     ["key 'boundary.x_min.mach'", "exceed thermally perfect air's range", "from Mach 11."]),
    ("porosity alpha_g > 1",
     append("[[porosity]]\nx_min = 0.2\nx_max = 0.4\nalpha_g = 1.5\n"), [CASE], 1,
     ["key 'porosity[0].alpha_g'", "(0, 1]"]),
    ("porosity alpha_g = 0",
     append("[[porosity]]\nx_min = 0.2\nx_max = 0.4\nalpha_g = 0.0\n"), [CASE], 1,
     ["key 'porosity[0].alpha_g'"]),
    ("porosity box with x_max < x_min",
     append("[[porosity]]\nx_min = 0.4\nx_max = 0.2\nalpha_g = 0.5\n"), [CASE], 1,
     ["key 'porosity[0].x_max'"]),
    # Changed nothing, without a word.
    ("porosity box outside the domain",
     append("[[porosity]]\nx_min = 2.0\nx_max = 3.0\nalpha_g = 0.5\n"), [CASE], 1,
     ["case.toml", "key 'porosity[0]'", "outside the domain"]),
    # A sharp box between two cell centres (dx = 0.05) changed nothing, without a word.
    ("porosity box between cell centres",
     append("[[porosity]]\nx_min = 0.3\nx_max = 0.301\nalpha_g = 0.5\n"), [CASE], 1,
     ["case.toml", "key 'porosity[0]'", "contains no cell centre"]),
    # The product of overlapping boxes underflowed to 0: the solver's error named no file or key.
    ("porosity boxes whose product underflows",
     append("[[porosity]]\nx_min = 0.1\nx_max = 0.2\nalpha_g = 1e-200\n"
            "[[porosity]]\nx_min = 0.15\nx_max = 0.3\nalpha_g = 1e-200\n"), [CASE], 1,
     ["case.toml", "key 'porosity[1].alpha_g'", "porosity[0], porosity[1]", "underflows"]),
    ("probe outside the domain", replace("middle = [0.5, 0.0]", "middle = [1.5, 0.0]"), [CASE], 1,
     ["case.toml", "key 'probes.middle'", "outside the domain"]),
    ("history row outside the domain", append("[output]\nrow_history_y = 7.0\n"), [CASE], 1,
     ["case.toml", "key 'output.row_history_y'", "outside the domain"]),
    ("a directory as the case file", None, ["."], 1, [".: is a directory, not a case file"]),
    # Names head the columns of probes.csv (a comma, quote or newline used to corrupt it) and
    # are read back as dotted keys ('a.b' used to be reported missing).
    ("probe name with a comma", replace("middle = [0.5, 0.0]", '"mid,dle" = [0.5, 0.0]'), [CASE],
     1, ["case.toml", "key 'probes'", "probe name 'mid,dle'"]),
    ("probe name with a quote", replace("middle = [0.5, 0.0]", '"mid\\"dle" = [0.5, 0.0]'),
     [CASE], 1, ["key 'probes'", "probe name 'mid\"dle'"]),
    ("probe name with a newline", replace("middle = [0.5, 0.0]", '"mid\\ndle" = [0.5, 0.0]'),
     [CASE], 1, ["key 'probes'", "probe name 'mid\ndle'"]),
    ("probe name with a dot", replace("middle = [0.5, 0.0]", '"mid.dle" = [0.5, 0.0]'), [CASE], 1,
     ["key 'probes'", "probe name 'mid.dle'", "without '.'"]),
    # '[' starts an array index in a dotted key: "a[0]" was reported as missing.
    ("probe name with a bracket", replace("middle = [0.5, 0.0]", '"a[0]" = [0.5, 0.0]'), [CASE],
     1, ["key 'probes'", "probe name 'a[0]'", "'['"]),
    ("probe with one coordinate", replace("middle = [0.5, 0.0]", "middle = [0.5]"), [CASE], 1,
     ["key 'probes.middle'", "[x, y]"]),
    ("TOML syntax error", replace("nx = 20", "nx = = 20"), [CASE], 1,
     ["case.toml:2:", "TOML syntax error"]),
    ("TOML duplicate key", replace("nx = 20", "nx = 20\nnx = 30"), [CASE], 1,
     ["case.toml:3:", "TOML syntax error"]),
    # Was read for ever.
    ("/dev/zero as the case file", None, ["/dev/zero"], 1,
     ["/dev/zero: not a regular file, not a case file"]),
    # The read failed (EIO) and was taken as the end of an empty file ("key 'grid.x_min': missing").
    ("/proc/self/mem as the case file", None, ["/proc/self/mem"], 1,
     ["/proc/self/mem: cannot read case file"]),
    # A name too long for stat() gave a bare "filesystem error: status: File name too long".
    ("dem.script with a name too long", None, [CASE, "--set", "dem.script=" + "x" * 300], 1,
     ["case.toml", "key 'dem.script'", "cannot open LIGGGHTS script", "File name too long"]),
    ("missing case file", None, ["does_not_exist.toml"], 1,
     ["does_not_exist.toml", "cannot open case file"]),
    ("no case file on the command line", None, [], 1, ["no case file", "usage"]),
    ("two case files", None, [CASE, CASE], 1, ["more than one case file"]),
    ("unknown option", None, [CASE, "--frobnicate"], 1, ["unknown option '--frobnicate'"]),
    ("--set without '='", None, [CASE, "--set", "grid.nx"], 1,
     ["--set grid.nx", "expected key=value"]),
    ("--set without a value", None, [CASE, "--set"], 1, ["--set needs a value"]),
    ("--out without a value", None, [CASE, "--out"], 1, ["--out needs a value"]),
    # Used to write to the default directory.
    ("--out with an empty value", None, [CASE, "--out", ""], 1, ["--out needs a value"]),
    ("empty output.dir", append('[output]\ndir = ""\n'), [CASE], 1,
     ["case.toml", "key 'output.dir'", "must not be empty"]),
    # Used to set grid.nx, and to replace all of [grid].
    ("--set of a key ending in '.'", None, [CASE, "--set", "grid.nx.=5"], 1,
     ["--set grid.nx.=5", "key 'grid.nx.' has an empty part"]),
    ("--set of a table's empty key", None, [CASE, "--set", "grid.=5"], 1,
     ["--set grid.=5", "has an empty part"]),
    # Used to drop the second line.
    ("--set over two lines", None, [CASE, "--set", "grid.nx=50\ngrid.ny=3"], 1,
     ["--set grid.nx=50", "must be on one line"]),
    # The error blamed the case file for a value the command line gave.
    ("--set of a bad value", None, [CASE, "--set", "grid.nx=abc"], 1,
     ["case.toml (--set grid.nx=abc): key 'grid.nx'", "expected an integer, got string"]),
    ("--set of an unknown key", None, [CASE, "--set", "numerics.flux_name=hllc"], 1,
     ["unknown key 'numerics.flux_name'"]),
    ("--set into a non-table", None, [CASE, "--set", "grid.nx.cells=3"], 1,
     ["case.toml (--set grid.nx.cells=3)", "'nx' is an integer, not a table"]),
    # A post-shock state whose energy overflows (an ambient T of 1e308) was met only as an
    # unphysical first cell (exit 3).
    ("shock inflow into an ambient T of 1e308", None,
     [CASE, "--set", "boundary.x_min.type=shock_inflow", "--set", "boundary.x_min.mach=2.0",
      "--set", "boundary.x_min.p_ambient=1.0e5", "--set", "boundary.x_min.T_ambient=1e308"], 1,
     ["key 'boundary.x_min.mach'", "the post-shock state's energy", "is not a finite number"]),
    # With 4 cells (centres 0.125 ... 0.875) a split at 0.9 left initial.right in no cell: the
    # run went on with the left state everywhere.
    ("a Riemann split with no cell on one side",
     lambda text: replace("x_split = 0.5", "x_split = 0.9")(replace("nx = 20", "nx = 4")(text)),
     [CASE], 1, ["key 'initial.x_split'", "has no cell centre on its right"]),
    # A 1-D run's default height is one cell: a cell size that underflows blamed grid.y_max,
    # which the file does not have.
    ("a 1-D cell size that underflows", None, [CASE, "--set", "grid.x_max=5e-324", "--set",
                                               "grid.x_min=0.0"], 1,
     ["key 'grid.x_max'", "a 1-D run's default height, is not a positive number"]),
    # Array elements are numbers as single values are: finite, and integers taken as doubles
    # (2^63 - 1 was refused as "an element of type integer"; a string is named by its index).
    ("a probe coordinate that is nan", None, [CASE, "--set", "probes.middle=[0.5, nan]"], 1,
     ["key 'probes.middle'", "element 1 must be a finite number"]),
    ("a probe coordinate that is a huge integer", None,
     [CASE, "--set", "probes.middle=[0.5, 9223372036854775807]"], 1,
     ["key 'probes.middle'", "outside the domain"]),
    ("a probe coordinate that is a string", None, [CASE, "--set", "probes.middle=[0.5, \"y\"]"], 1,
     ["key 'probes.middle'", "found an element of type string (element 1)"]),
    # A quoted key with a dot is a key of that name: it read as the used path and was ignored.
    ("a quoted dotted key", lambda text: '"grid.nx" = 400\n' + text, [CASE], 1,
     ["case.toml", "unknown key '\"grid.nx\"'", "a quoted key with a dot"]),
    # A table spelt [DEM] beside a [dem.variables]: "dem.script missing" did not say why.
    ("a table in the wrong case", append("[DEM]\nscript = \"in.x\"\n[dem.variables]\na = 1\n"),
     [CASE], 1, ["key 'dem.script': missing (required); the file has 'DEM.script': keys are "
                 "case-sensitive"]),
    # Said only "'porosity' is not a table", naming neither the file nor why.
    ("--set into an array of tables", append("[[porosity]]\nx_min = 0.2\nx_max = 0.4\nalpha_g = 0.5\n"),
     [CASE, "--set", "porosity.alpha_g=0.6"], 1,
     ["case.toml (--set porosity.alpha_g=0.6)", "'porosity' is an array of tables ([[porosity]])"]),
    # Used to be silently ignored (the key 'porosity[0]' became a new, unread table).
    ("--set into an array of tables",
     append("[[porosity]]\nx_min = 0.2\nx_max = 0.4\nalpha_g = 0.5\n"),
     [CASE, "--set", "porosity[0].alpha_g=0.9"], 1,
     ["--set porosity[0].alpha_g=0.9", "array of tables"]),
    ("--set of an out-of-range cfl", None, [CASE, "--set", "numerics.cfl=0"], 1,
     ["key 'numerics.cfl'"]),
    # Used to run for ever in steps of 1e-300 s.
    ("a vanishing cfl", None, [CASE, "--set", "numerics.cfl=1e-300"], 1,
     ["key 'numerics.cfl'", "got 1e-300"]),
    # Used to run for ever, writing a snapshot every 1e-300 s.
    ("a vanishing field_interval", None, [CASE, "--set", "output.field_interval=1e-300"], 1,
     ["key 'output.field_interval'", "1e+298 files", "limit of 1000"]),
    ("a vanishing dem.dump_interval", None, [COUPLED_CASE, "--set", "dem.dump_interval=1e-300"], 1,
     ["coupled_small.toml", "key 'dem.dump_interval'", "limit of 100000"]),
    # Used to wrap round to 400 cells and run.
    ("grid.nx beyond an int", None, [CASE, "--set", "grid.nx=4294967696"], 1,
     ["key 'grid.nx'", "4294967696"]),
    # Used to overflow the cell count and crash writing past the arrays.
    ("more cells than an int indexes", None,
     [CASE, "--set", "grid.nx=65532", "--set", "grid.ny=65533", "--set", "grid.y_max=1"], 1,
     ["key 'grid.ny'", "65532 x 65533"]),
    # Used to "complete" with dx = inf.
    ("an infinitely wide domain", None,
     [CASE, "--set", "grid.x_min=-1e308", "--set", "grid.x_max=1e308"], 1,
     ["key 'grid.x_max'", "finite"]),
    # Used to run silently with a height of one dx (the 1-D default).
    ("a 2-D grid without y_max", None, [CASE, "--set", "grid.ny=4"], 1,
     ["key 'grid.y_max'", "missing"]),
    # Each used to run for ever, in steps of 1e-302 s and 1e-152 s that still moved the clock.
    ("a domain 1e-300 m long", None,
     [CASE, "--set", "grid.x_max=1e-300", "--set", "initial.x_split=5e-301", "--set",
      "probes.middle=[0.0, 0.0]"], 1,
     ["CFL time step is 2.113e-302 s", "time.t_end", "more gas steps (more than 1e+09)"]),
    ("a sound speed of 1e150 m/s", None, [CASE, "--set", "gas.gamma=1e300"], 1,
     ["CFL time step is 2.500e-152 s", "gas.gamma"]),
    # Used to run to t_impact = 21 s of a shock that had left the domain long before.
    ("impact_x outside the domain", None,
     [CASE, "--set", "initial={ type = \"shock\", mach = 2.0, x_shock = 0.2, impact_x = 50.0, "
                     "ambient = { rho = 1.0, p = 1.0 } }"], 1,
     ["case.toml", "key 'initial.impact_x'", "outside the domain"]),
    # Named keys 'dem.variables.den.sity' and '...density[0]' missing, though the file has them.
    ("dem.variables name with a dot", None,
     [COUPLED_CASE, "--set", "dem.variables={ \"den.sity\" = 2500 }"], 1,
     ["coupled_small.toml", "key 'dem.variables'", "variable name 'den.sity'"]),
    ("dem.variables name with a bracket", None,
     [COUPLED_CASE, "--set", "dem.variables={ \"density[0]\" = 2500 }"], 1,
     ["key 'dem.variables'", "variable name 'density[0]'"]),
    # The Rankine-Hugoniot iteration's failure used to name neither file nor key.
    ("a shock the relations cannot be solved for", None,
     [CASE, "--set", "boundary.x_min.type=shock_inflow", "--set", "boundary.x_min.mach=1.000001",
      "--set", "boundary.x_min.p_ambient=1.0", "--set", "boundary.x_min.T_ambient=1.0"], 1,
     ["case.toml", "key 'boundary.x_min.mach'", "did not converge"]),
    # Slab split on 2 ranks gives 2 + 1 columns: rank 1 alone cannot hold the stencil. All ranks
    # must agree on the error, or the other one waits forever in the first collective call.
    # The message named neither file nor key.
    ("grid too small for 2 ranks", replace("nx = 20", "nx = 3"), [CASE], 2,
     ["case.toml", "key 'grid.nx'", "grid.nx = 3", "too small for 2 MPI ranks"]),
    ("x_cuts leaving a rank no columns", append("[parallel]\nx_cuts = [0.01]\n"), [CASE], 2,
     ["case.toml", "key 'parallel.x_cuts'", "leaves rank 0 fewer than 2 columns"]),
    # Named no file; and a misspelt required key was reported only as missing.
    ("two x_cuts for 2 ranks", append("[parallel]\nx_cuts = [0.3, 0.6]\n"), [CASE], 2,
     ["case.toml", "key 'parallel.x_cuts'", "2 cuts for 2 MPI ranks"]),
    ("misspelt required key", replace("nx = 20\n", "nxx = 20\n"), [CASE], 1,
     ["key 'grid.nx': missing (required); the file has 'grid.nxx': misspelt?"]),
    # Only rank 0 creates the directory and opens the files: the other rank must learn of its
    # failure (it used to wait for it in a barrier forever).
    ("output directory below a file, 2 ranks", None, [CASE, "--out", CASE + "/out"], 2,
     ["output directory", "case.toml/out", "Not a directory"]),
    # Used to run, with a t_impact measured from a shock outside the domain (the probe saw it 5x
    # earlier), and a Riemann problem with one of its states in no cell.
    ("x_shock outside the domain", None,
     [CASE, "--set", "initial={ type = \"shock\", mach = 2.0, x_shock = -2.0, impact_x = 0.5, "
                     "ambient = { rho = 1.0, p = 1.0 } }"], 1,
     ["case.toml", "key 'initial.x_shock'", "outside the domain"]),
    ("x_split outside the domain", None, [CASE, "--set", "initial.x_split=5"], 1,
     ["case.toml", "key 'initial.x_split'", "outside the domain"]),
    # A single row has no y faces: the inflow was ignored, the result that of no inflow.
    ("y inflow in a 1-D run", None,
     [CASE, "--set", "boundary.y_min={ type = \"inflow\", state = { rho = 5, p = 5, v = 3 } }"], 1,
     ["case.toml", "key 'boundary.y_min.type'", "1-D run"]),
    # p = rho R T overflows: the inflow state went unphysical at t = 8 ms (exit 3) ...
    ("inflow state whose p overflows", None,
     [CASE, "--set", "boundary.x_min={ type = \"inflow\", state = { T = 1e300, rho = 1e10 } }"], 1,
     ["case.toml", "key 'boundary.x_min.state'", "p = rho R T", "not a finite positive number"]),
    # ... and the initial one stopped rank 0 alone, with no key, while rank 1 waited for ever.
    ("initial state whose p overflows, 2 ranks", None,
     [CASE, "--set", "initial.left={ T = 1e300, rho = 1e10 }"], 2,
     ["case.toml", "key 'initial.left'", "not a finite positive number"]),
    # rho u^2 / 2 overflows: the run stopped on a zero time step (or a NaN, exit 3), naming no key.
    ("initial state whose energy overflows", None,
     [CASE, "--set", "initial.left={ rho = 1.0, p = 1.0, u = 1e200 }"], 1,
     ["case.toml", "key 'initial.left.u'", "energy", "not a finite number"]),
    # Its energy is finite, its energy flux u (E + p) is not: the run stopped on a zero time step
    # naming no key (or, with a tiny t_end, on a NaN pressure at t = 1e-153 s, exit 3).
    ("initial state whose energy flux overflows", None,
     [CASE, "--set", "initial.left={ rho = 1.0, p = 1.0, u = 1e150 }"], 1,
     ["case.toml", "key 'initial.left.u'", "energy flux", "not a finite number"]),
    ("inflow state whose energy overflows", None,
     [CASE, "--set", "boundary.x_min={ type = \"inflow\", state = { rho = 1, p = 1, u = 1.7976931348623157e308 } }"], 1,
     ["case.toml", "key 'boundary.x_min.state.u'", "energy", "not a finite number"]),
    # A NUL (\u0000) cut the string where it reached a C API: output.dir "z2\u0000junk" made z2
    # and failed with a message cut at the NUL, dem.script "in.x\u0000y" ran in.x, a
    # dem.variables value reached LIGGGHTS cut short.
    ("NUL in output.dir", append('[output]\ndir = "z2\\u0000junk"\n'), [CASE], 1,
     ["case.toml", "key 'output.dir'", "control character U+0000"]),
    ("NUL in dem.script", None, [CASE, "--set", 'dem.script="case.toml\\u0000x"'], 1,
     ["case.toml", "key 'dem.script'", "control character U+0000"]),
    ("NUL in a dem.variables value", None,
     [CASE, "--set", "dem.script=case.toml", "--set", 'dem.variables.x="2460\\u0000junk"'], 1,
     ["case.toml", "key 'dem.variables.x'", "control character U+0000"]),
    # The second --out silently won.
    ("--out twice", None, [CASE, "--out", "a", "--out", "b"], 1, ["--out given twice ('a', 'b')"]),
    # The later --set of the same key silently won.
    ("--set of the same key twice", None,
     [CASE, "--set", "grid.nx=40", "--set", "grid.nx=41"], 1,
     ["--set of key 'grid.nx' given twice ('grid.nx=40', 'grid.nx=41')"]),
    # The table set whole after one of its keys replaced it without a word (grid.nx = 41 ran);
    # in the other order the key changed the table's value.
    ("--set of a key and then of its table", None,
     [CASE, "--set", "grid.nx=40", "--set", "grid={ nx = 41, x_min = 0.0, x_max = 1.0 }"], 1,
     ["--set of key 'grid' overlaps the --set of 'grid.nx'"]),
    ("--set of a table and then of its key", None,
     [CASE, "--set", "grid={ nx = 41, x_min = 0.0, x_max = 1.0 }", "--set", "grid.nx=40"], 1,
     ["--set of key 'grid.nx' overlaps the --set of 'grid'"]),
]


def mach_2_shock_fed_by_shock_inflow(inflow_mach):
    """The base case with a Mach 2 shock from x = 0.2 into (rho, p) = (1, 1) instead of Sod's
    states, and x_min a shock_inflow of Mach inflow_mach into the same ambient (T = p/(rho R) = 1)."""
    def edit(text):
        text = replace("[boundary.x_min]\ntype = \"outflow\"",
                       f"[boundary.x_min]\ntype = \"shock_inflow\"\nmach = {inflow_mach}\n"
                       "p_ambient = 1.0\nT_ambient = 1.0")(text)
        return replace("type = \"riemann\"\nx_split = 0.5\nleft = { rho = 1.0, p = 1.0 }\n"
                       "right = { rho = 0.125, p = 0.1 }",
                       "type = \"shock\"\nmach = 2.0\nx_shock = 0.2\n"
                       "ambient = { rho = 1.0, p = 1.0 }")(text)
    return edit


# Inputs that run (exit 0) but must warn, or must not: (name, edit, arguments, substrings that
# must be in the output, substrings that must not).
WARNED_INPUTS = [
    ("kappa with first-order reconstruction", replace('reconstruction = "muscl"', 'reconstruction = "first_order"'),
     [CASE], ["key 'numerics.kappa': ignored"], []),
    # docs/schemes.md: forward Euler with MUSCL is stable only up to CFL 0.2-0.6.
    ("euler with MUSCL at CFL 0.5", replace("cfl = 0.5", 'cfl = 0.5\ntime_integrator = "euler"'), [CASE],
     ["key 'numerics.cfl': 0.5 with time_integrator = euler and MUSCL"], []),
    ("euler with MUSCL at CFL 0.2", replace("cfl = 0.5", 'cfl = 0.2\ntime_integrator = "euler"'), [CASE],
     [], ["warning"]),
    ("rk3 with MUSCL at CFL 1", replace("cfl = 0.5", "cfl = 1.0"), [CASE], [], ["warning"]),
    # A Mach 8 shock reflected at a wall heats the air beyond 6000 K, where the NASA-7
    # polynomials are extrapolated: the run went on without a word.
    ("thermally perfect air beyond its range",
     lambda text: thermally_perfect(text).replace(
         "[boundary.x_max]\ntype = \"outflow\"", "[boundary.x_max]\ntype = \"wall\"").replace(
         "type = \"riemann\"\nx_split = 0.5\nleft = { p = 1.0e5, T = 300.0 }\n"
         "right = { p = 1.0e4, T = 300.0 }",
         "type = \"shock\"\nmach = 8.0\nx_shock = 0.5\nambient = { p = 1.0e4, T = 300.0 }").replace(
         "nx = 20", "nx = 200").replace("t_end = 0.01", "t_end = 1e-3"),
     [CASE], ["K, outside thermally perfect air's range 200-6000 K", "in cell (i = 199, j = 0)"], []),
    # A snapshot time after the end was dropped without a word (t_impact = 0.127 s > t_end).
    ("field time after the end",
     lambda text: append("[output]\nfield_times_after_impact = [0.001]\n")(replace(
         "type = \"riemann\"\nx_split = 0.5\nleft = { rho = 1.0, p = 1.0 }\n"
         "right = { rho = 0.125, p = 0.1 }",
         "type = \"shock\"\nmach = 2.0\nx_shock = 0.2\nimpact_x = 0.5\n"
         "ambient = { rho = 1.0, p = 1.0 }")(text)),
     [CASE], ["key 'output.field_times_after_impact': 1 of the times lie after the end"], []),
    # An initial shock fed through x_min by another shock's post-shock state (a Mach typed twice,
    # differently) started a second wave there without a word; fed by its own, no warning.
    ("shock inflow unlike the initial shock", mach_2_shock_fed_by_shock_inflow(2.5), [CASE],
     ["key 'boundary.x_min': its inflow state", "is not the initial shock's post-shock state"], []),
    ("shock inflow of the initial shock", mach_2_shock_fed_by_shock_inflow(2.0), [CASE], [],
     ["warning"]),
    # A smoothed porosity box whose edge is wider than itself reached its alpha_g nowhere
    # (0.968 at best for 0.5), without a word; with a narrow edge, no warning.
    ("porosity edge wider than its box",
     append("[[porosity]]\nx_min = 0.3\nx_max = 0.4\nalpha_g = 0.5\nedge_width = 10.0\n"), [CASE],
     ["key 'porosity[0].edge_width': with it no cell centre gets even half"], []),
    ("porosity with a narrow edge",
     append("[[porosity]]\nx_min = 0.3\nx_max = 0.4\nalpha_g = 0.5\nedge_width = 0.01\n"), [CASE],
     [], ["warning"]),
    # A run cut short by time.max_steps read as completed, with no word that it ended early.
    ("max_steps before t_end", replace("t_end = 0.01", "t_end = 1.0\nmax_steps = 3"), [CASE],
     ["time.max_steps = 3 ended the run at t = ", "before time.t_end = 1.000000e+00 s"], []),
    ("max_steps beyond t_end", replace("t_end = 0.01", "t_end = 0.01\nmax_steps = 100000"), [CASE],
     [], ["warning"]),
]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cfddem", required=True)
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--workdir", required=True)
    # AddressSanitizer reserves terabytes of address space for its shadow memory at start-up, so
    # a cfddem built with it cannot start under the address-space limit of the check below.
    parser.add_argument("--no-address-space-limit", action="store_true",
                        help="skip the check run under an address-space limit (an ASan build)")
    args = parser.parse_args()
    fresh_directory(args.workdir)

    def directory_of(number, name):
        return os.path.join(args.workdir, f"{number:02d}_" + re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_"))

    def run(number, name, text, arguments, ranks):
        directory = directory_of(number, name)
        os.makedirs(directory)
        case_path = os.path.join(directory, "case.toml")
        with open(case_path, "w") as f:
            f.write(text)
        command = [args.cfddem] + [a.replace(CASE, case_path) for a in arguments]
        if arguments == [CASE]:
            command += ["--out", os.path.join(directory, "out")]
        result = run_with_limit(on_ranks(command, ranks, args.mpiexec), TIMEOUT_SECONDS, directory)
        if result is None:
            return None, f"(no exit within {TIMEOUT_SECONDS} s: hang)"
        return result.returncode, result.stdout + result.stderr

    failures = []
    code, output = run(0, "base case", BASE_CASE, [CASE], 1)
    if code != 0:
        print(f"FAIL: the unedited base case exited with {code}:\n{output}")
        return 1
    print("base case runs: exit 0")

    # The runs are independent and mostly wait for MPI start-up: a few at a time.
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(
            lambda numbered: run(numbered[0], numbered[1][0],
                                 numbered[1][1](BASE_CASE) if numbered[1][1] else BASE_CASE,
                                 numbered[1][2], numbered[1][3]),
            enumerate(BAD_INPUTS, start=1)))

    print(f"{'bad input':42} {'exit':>4}  message")
    for (name, _, _, _, substrings), (code, output) in zip(BAD_INPUTS, results):
        message = " | ".join(line for line in output.splitlines() if "error" in line)[:150]
        print(f"{name:42} {str(code):>4}  {message or output.strip()[:150]}")
        problems = []
        if code != 1:
            problems.append(f"exit code {code}, expected 1")
        missing = [s for s in substrings if s not in output]
        if missing:
            problems.append(f"message lacks {missing}")
        if output.count("cfddem: error:") > 1:
            problems.append("the error is printed more than once")
        if problems:
            failures.append(f"{name}: {'; '.join(problems)}\n    output: {output.strip()}")

    print(f"{len(BAD_INPUTS)} bad inputs checked")
    for number, (name, edit, arguments, present, absent) in enumerate(WARNED_INPUTS, start=len(BAD_INPUTS) + 1):
        code, output = run(number, name, edit(BASE_CASE), arguments, 1)
        problems = [f"exit code {code}, expected 0"] if code != 0 else []
        problems += [f"output lacks {s!r}" for s in present if s not in output]
        problems += [f"output has {s!r}" for s in absent if s in output]
        try:
            with open(os.path.join(directory_of(number, name), "out", "summary.json")) as f:
                recorded = " | ".join(json.load(f)["warnings"])
        except (OSError, ValueError, KeyError) as error:
            recorded = ""
            problems.append(f"no readable summary.json warnings: {error}")
        problems += [f"summary.json warnings lack {s!r}" for s in present if s not in recorded]
        if not present and recorded:
            problems.append(f"summary.json records warnings: {recorded}")
        print(f"{name:42} {str(code):>4}  {'ok' if not problems else '; '.join(problems)}")
        if problems:
            failures.append(f"{name}: {'; '.join(problems)}\n    output: {output.strip()}")
    print(f"{len(WARNED_INPUTS)} warned inputs checked")
    # A warning quotes the case file's path, which may hold any character: summary.json must still
    # be valid JSON and give the path back.
    odd = os.path.join(args.workdir, 'tab\tquote"back\\slash\x01')
    os.makedirs(odd)
    odd_case = os.path.join(odd, "case.toml")
    with open(odd_case, "w") as f:
        f.write(BASE_CASE.replace("cfl = 0.5", 'cfl = 0.5\ntime_integrator = "euler"'))
    result = subprocess.run([args.cfddem, odd_case, "--out", os.path.join(odd, "out")], capture_output=True,
                            text=True, timeout=TIMEOUT_SECONDS)
    try:
        with open(os.path.join(odd, "out", "summary.json")) as f:
            round_trip = any(odd_case in w for w in json.load(f)["warnings"])
    except (OSError, ValueError, KeyError) as error:
        round_trip = False
        print(f"summary.json unreadable: {error}")
    print(f"{'path with control characters in a warning':42} {result.returncode:>4}  "
          f"{'ok' if round_trip else 'summary.json does not give the path back'}")
    if result.returncode != 0 or not round_trip:
        failures.append("summary.json of a case whose path holds a tab, a quote, a backslash and \\x01")
    # The runs below that could eat the memory have their address space limited to 2 GB (not in
    # an ASan build: its shadow memory needs more).
    def limit_address_space():
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
    memory_limit = None if args.no_address_space_limit else limit_address_space
    # A grid beyond the memory used to stop with only "std::bad_alloc". At 2 GB of address space,
    # less than one field of this grid, the check needs no more memory than that.
    if args.no_address_space_limit:
        print(f"{'grid beyond the memory':42} skipped (--no-address-space-limit)")
    else:
        directory = os.path.join(args.workdir, "grid_beyond_memory")
        os.makedirs(directory)
        with open(os.path.join(directory, "case.toml"), "w") as f:
            f.write(BASE_CASE)
        result = subprocess.run(
            [args.cfddem, os.path.join(directory, "case.toml"), "--set", "grid.nx=20000", "--set",
             "grid.ny=20000", "--set", "grid.y_max=1", "--out", os.path.join(directory, "out")],
            capture_output=True, text=True, timeout=TIMEOUT_SECONDS, cwd=directory,
            preexec_fn=memory_limit)
        message = "grid.nx x grid.ny = 20000 x 20000 = 400000000 cells: the gas fields do not fit"
        output = result.stdout + result.stderr
        print(f"{'grid beyond the memory':42} {result.returncode:>4}  {output.strip()[:150]}")
        if result.returncode != 1 or message not in output:
            failures.append(f"grid beyond the memory: exit code {result.returncode} (expected 1), "
                            f"message must contain {message!r}\n    output: {output.strip()}")
    # A write that fails (here beyond a 4 MiB file-size limit; a full disk is the same) used to
    # crash in HDF5 at the exit (1 rank) or hang (2 ranks) with summary.json saying "completed",
    # and a text file cut off mid-number went unnoticed. The snapshot (4.9 MB at 10^5 cells)
    # is refused before HDF5 writes it; the centerline (6.8 MB at 4·10^4 cells) fails on writing.
    four_mebibytes = 4 << 20
    for cells, file_name in ((100000, "fields_0000.h5"), (40000, "final_centerline.csv")):
        for ranks in (1, 2):
            name = f"write beyond the file-size limit: {file_name}, {ranks} rank(s)"
            directory = os.path.join(args.workdir, f"file_size_limit_{cells}_{ranks}")
            os.makedirs(directory)
            with open(os.path.join(directory, "case.toml"), "w") as f:
                f.write(BASE_CASE)
            out = os.path.join(directory, "out")
            command = on_ranks([args.cfddem, os.path.join(directory, "case.toml"), "--set",
                                f"grid.nx={cells}", "--set", "time.t_end=1e-5", "--out", out],
                               ranks, args.mpiexec)
            try:
                result = subprocess.run(
                    command, capture_output=True, text=True, timeout=TIMEOUT_SECONDS, cwd=directory,
                    preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE,
                                                          (four_mebibytes, four_mebibytes)))
                code, output = result.returncode, result.stdout + result.stderr
            except subprocess.TimeoutExpired:
                code, output = None, "(no exit: hang)"
            try:
                with open(os.path.join(out, "summary.json")) as f:
                    status = json.load(f)["status"]
            except (OSError, ValueError, KeyError):
                status = "(no readable summary.json)"
            expected = f"{out}/{file_name}: cannot write"
            print(f"{name[:42]:42} {str(code):>4}  {status[:150]}")
            if code != 1 or expected not in output or not status.startswith("error: " + expected):
                failures.append(f"{name}: exit {code} (expected 1), status {status!r}; message must "
                                f"contain {expected!r}\n    output: {output.strip()[-600:]}")
    # An earlier run's outputs in the same directory used to stay beside a later run's: a
    # longer run's snapshots beyond the shorter one's, its centerline and row history after a
    # run that stopped before writing its own. Files that are not cfddem's stay.
    directory = os.path.join(args.workdir, "earlier_outputs")
    os.makedirs(directory)
    case = os.path.join(directory, "case.toml")
    with open(case, "w") as f:
        f.write(BASE_CASE)
    out = os.path.join(directory, "out")
    first = subprocess.run([args.cfddem, case, "--set", "output.field_interval=0.002", "--set",
                            "output.row_history_y=0.0", "--out", out], capture_output=True,
                           text=True, timeout=TIMEOUT_SECONDS, cwd=directory)
    earlier = sorted(os.listdir(out))
    with open(os.path.join(out, "notes.txt"), "w") as f:
        f.write("the user's own file\n")
    second = subprocess.run([args.cfddem, case, "--set", "time.t_end=0.001", "--out", out],
                            capture_output=True, text=True, timeout=TIMEOUT_SECONDS, cwd=directory)
    later = sorted(os.listdir(out))
    expected = sorted(["fields.xdmf", "fields_0000.h5", "fields_0001.h5", "final_centerline.csv",
                       "notes.txt", "probes.csv", "snapshots.csv", "summary.json"])
    print(f"{'earlier outputs in the output directory':42} {second.returncode:>4}  "
          f"{len(earlier)} files before, {later}")
    if first.returncode != 0 or "fields_0005.h5" not in earlier or second.returncode != 0 \
            or later != expected:
        failures.append(f"earlier outputs: first run exit {first.returncode} with {earlier}; "
                        f"second exit {second.returncode} left {later}, expected {expected}")
    # Files that are not regular: a FIFO as the case file, or included by the LIGGGHTS script
    # (read for the check of dem.variables), hung for ever; an included /dev/zero was read until
    # the memory ran out (std::bad_alloc); a symbolic-link loop as dem.script gave a bare
    # "filesystem error".
    directory = os.path.join(args.workdir, "not_regular")
    os.makedirs(directory)
    fifo, zero = os.path.join(directory, "fifo"), "/dev/zero"
    os.mkfifo(fifo)
    os.symlink("loop", os.path.join(directory, "loop"))
    case = os.path.join(directory, "case.toml")
    with open(case, "w") as f:
        f.write(BASE_CASE)
    for script_name, included in (("in.fifo", fifo), ("in.zero", zero)):
        with open(os.path.join(directory, script_name), "w") as f:
            f.write(f"variable foo equal 1\ninclude {included}\n")
    variable = ["--set", "dem.variables.bar=1"]  # not in the script: its includes are read
    for name, arguments, expected in (
            ("a FIFO as the case file", [fifo], [f"{fifo}: not a regular file, not a case file"]),
            ("a FIFO included by dem.script", [case, "--set", "dem.script=in.fifo"] + variable,
             ["key 'dem.script'", f"{fifo}: not a regular file, not a LIGGGHTS script"]),
            ("/dev/zero included by dem.script", [case, "--set", "dem.script=in.zero"] + variable,
             ["key 'dem.script'", f"{zero}: not a regular file, not a LIGGGHTS script"]),
            ("a symbolic-link loop as dem.script", [case, "--set", "dem.script=loop"],
             ["key 'dem.script'", "cannot open LIGGGHTS script", "symbolic links"])):
        try:
            result = subprocess.run(
                [args.cfddem] + arguments + ["--out", os.path.join(directory, "out")],
                capture_output=True, text=True, timeout=20, cwd=directory, preexec_fn=memory_limit)
            code, output = result.returncode, result.stdout + result.stderr
        except subprocess.TimeoutExpired:
            code, output = None, "(no exit within 20 s: hang)"
        print(f"{name:42} {str(code):>4}  {output.strip()[:150]}")
        if code != 1 or any(s not in output for s in expected):
            failures.append(f"{name}: exit code {code} (expected 1), message must contain "
                            f"{expected}\n    output: {output.strip()[:600]}")
    # Asking for the usage is no error: it goes to stdout, exit 0, and nothing runs (it used to be
    # printed as "cfddem: error: usage: ..." with exit 1).
    directory = os.path.join(args.workdir, "help")
    os.makedirs(directory)
    result = subprocess.run([args.cfddem, "--help"], capture_output=True, text=True,
                            timeout=TIMEOUT_SECONDS, cwd=directory)
    print(f"{'--help':42} {result.returncode:>4}  {(result.stdout.strip().splitlines() or [''])[0][:150]}")
    if (result.returncode != 0 or not result.stdout.startswith("usage: cfddem CASE.toml")
            or result.stderr or os.listdir(directory)):
        failures.append(f"--help: exit {result.returncode}, stdout {result.stdout[:80]!r}, "
                        f"stderr {result.stderr[:80]!r}, files {os.listdir(directory)}")
    return verdict(failures)


if __name__ == "__main__":
    sys.exit(main())
