#!/usr/bin/env bash
# The validation scene end to end: curtain parcels (seeded), the coupled run, the plots.
#   scripts/run_shock_curtain.sh [4mm|2mm] [--np N] [--out DIR] [--set key=value ...]
# 4 mm: 500 x 50 cells, 3045 parcels (default); 2 mm: 1000 x 100 cells, 3093 parcels.
# A relative --out is taken from the caller's directory; the default is results/ in the repository.
# The plots and numbers of an earlier run in DIR are removed first.
set -euo pipefail
caller=$(pwd)
cd "$(dirname "$0")/.."

resolution=4mm
ranks=1
out=""
extra=()
usage="usage: scripts/run_shock_curtain.sh [4mm|2mm] [--np N] [--out DIR] [--set key=value ...]"
while [ $# -gt 0 ]; do
  case "$1" in
    4mm|2mm) resolution=$1 ;;
    --np|--out)
      if [ $# -lt 2 ]; then echo "run_shock_curtain: $1 needs a value; $usage" >&2; exit 1; fi
      if [ "$1" = --np ]; then ranks=$2; else out=$2; fi
      shift ;;
    --set)
      if [ $# -lt 2 ]; then echo "run_shock_curtain: --set needs key=value; $usage" >&2; exit 1; fi
      extra+=("$1" "$2"); shift ;;
    --set=*) extra+=(--set "${1#--set=}") ;;
    --np=*) ranks=${1#--np=} ;;
    -h|--help) echo "$usage"; exit 0 ;;
    --out=*) out=${1#--out=} ;;
    *) echo "run_shock_curtain: unknown argument '$1' (grids: 4mm, 2mm); $usage" >&2; exit 1 ;;
  esac
  shift
done
if ! [[ "$ranks" =~ ^[1-9][0-9]*$ ]]; then echo "run_shock_curtain: --np '$ranks' is not a positive integer" >&2; exit 1; fi
# A relative --out is the caller's; the default lies in the repository.
case $out in
  "") ;;
  /*) ;;
  *) out="$caller/$out" ;;
esac
case $resolution in
  4mm) grid=(--set grid.nx=500 --set grid.ny=50); parcels=3045 ;;
  2mm) grid=(--set grid.nx=1000 --set grid.ny=100); parcels=3093 ;;
esac
out=${out:-$(pwd)/results/shock_curtain_${resolution}_np${ranks}}
if [[ "$out" =~ [[:space:]] ]]; then
  echo "run_shock_curtain: the output directory '$out' contains white space, which LIGGGHTS' read_data cannot take: choose another --out" >&2
  exit 1
fi
if [ ! -x ./build/cfddem ]; then
  echo "run_shock_curtain: ./build/cfddem not found: build first (bash scripts/setup.sh, or scripts/run_main.sh)" >&2
  exit 1
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
# An earlier run's plots and numbers must not stand beside a run that stops (cfddem removes its
# own earlier files).
rm -f "$out"/fig[0-9]*_*.png "$out/validation_numbers.json" "$out/energy_budget.json"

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
