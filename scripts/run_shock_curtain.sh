#!/usr/bin/env bash
# The validation scene end to end: curtain parcels (seeded), the coupled run, the plots.
#   scripts/run_shock_curtain.sh [4mm|2mm] [--np N] [--out DIR] [cfddem --set options...]
# 4 mm: 500 x 50 cells, 3045 parcels (default); 2 mm: 1000 x 100 cells, 3093 parcels.
set -euo pipefail
cd "$(dirname "$0")/.."

resolution=4mm
ranks=1
out=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    4mm|2mm) resolution=$1 ;;
    --np) ranks=$2; shift ;;
    --out) out=$2; shift ;;
    *) extra+=("$1") ;;
  esac
  shift
done
case $resolution in
  4mm) grid=(--set grid.nx=500 --set grid.ny=50); parcels=3045 ;;
  2mm) grid=(--set grid.nx=1000 --set grid.ny=100); parcels=3093 ;;
esac
out=${out:-results/shock_curtain_${resolution}_np${ranks}}
mkdir -p "$out"
out=$(cd "$out" && pwd)

/usr/bin/python3 scripts/make_curtain.py --parcels "$parcels" --seed 1 --out "$out/curtain_$parcels.data"
launcher=()
if [ "$ranks" -gt 1 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  launcher=(mpirun --oversubscribe -np "$ranks")
fi
"${launcher[@]}" ./build/cfddem cases/shock_curtain/shock_curtain.toml --out "$out" "${grid[@]}" \
  --set "dem.variables.data_file=$out/curtain_$parcels.data" "${extra[@]}"
/usr/bin/python3 scripts/plot_shock_curtain.py "$out"
echo "run_shock_curtain: results and plots are in $out/"
