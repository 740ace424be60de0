"""How the driver checks start cfddem: in a fresh directory, on N ranks through mpiexec, with a
time limit so that a hang fails the check instead of stalling ctest."""
import argparse
import os
import pathlib
import shutil
import subprocess
import sys


def on_ranks(command, ranks, mpiexec):
    """The command itself on one rank, else under mpiexec (as root, oversubscribed: CI runs so)."""
    if ranks <= 1:
        return command
    return [mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + command


def run_with_limit(command, seconds, cwd=None):
    """The finished process (output captured), or None if it ran longer than `seconds`."""
    try:
        return subprocess.run(command, capture_output=True, text=True, timeout=seconds, cwd=cwd)
    except subprocess.TimeoutExpired:
        return None


def run_to_success(command, seconds, label):
    """Runs a command that must exit 0 within `seconds`; else the check fails here, naming it."""
    print("running:", " ".join(command), flush=True)
    result = run_with_limit(command, seconds)
    if result is None:
        sys.exit(f"FAIL: {label}: no exit within {seconds} s (hang?)")
    if result.returncode != 0:
        sys.exit(f"FAIL: {label}: exit code {result.returncode}\n{result.stdout}\n{result.stderr}")
    return result


def repository_check_arguments():
    """--cfddem EXE --root REPO --workdir DIR, for the checks of the docs against cfddem: the
    executable, the repository and an emptied work directory, as absolute paths."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--cfddem", required=True)
    parser.add_argument("--root", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    workdir = pathlib.Path(args.workdir).resolve()
    fresh_directory(str(workdir))
    return args.cfddem, pathlib.Path(args.root).resolve(), workdir


def fresh_directory(path):
    """An empty directory at `path` (what a previous run left there removed)."""
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
