#!/usr/bin/env bash
# Quick start, command 1: install, build and run the main job end to end: the shock /
# particle-curtain validation scene at 4 mm (results and plots in results/shock_curtain_4mm_np1/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/run_shock_curtain.sh 4mm "$@"
