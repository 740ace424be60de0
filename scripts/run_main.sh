#!/usr/bin/env bash
# Quick start, command 1: install, build and run the default case end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
case_file=cases/shock_porous_curtain/shock_porous_curtain.toml
out=results/shock_porous_curtain
./build/cfddem "$case_file" --out "$out" "$@"
/usr/bin/python3 scripts/plot_gas_run.py "$out"
echo "run_main: results and plots are in $out/"
