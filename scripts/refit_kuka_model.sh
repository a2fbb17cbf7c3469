#!/usr/bin/env bash
# Regenerates plants/models/kuka_lwr4_fitted.urdf, the KUKA study's baseline rigid-body model, with
# `idlearn fit-rbd kuka_fit` (about 25 s), keeping the file's header comment. Usage: scripts/refit_kuka_model.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/bin/idlearn" fit-rbd kuka_fit --out "$out"
target=$root/plants/models/kuka_lwr4_fitted.urdf
{
  head -n 1 "$out/fitted_model.urdf"
  sed -n '/^<!--/,/-->$/p' "$target"
  tail -n +2 "$out/fitted_model.urdf"
} >"$target.tmp"
mv "$target.tmp" "$target"
echo "wrote $target; update the RMSE figures in its header comment from the fit report above"
