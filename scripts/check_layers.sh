#!/usr/bin/env bash
# Checks the layering rule: a layer includes only its own headers and those of lower layers.
#   layer 1 solvers/  <  2 blocks/framework/  <  3 blocks/, blocks/models/  <  4 plants/
#         <  5 diagrams/, diagrams/planar/ (scenarios)  <  6 diagrams/cli/ (the application)
# tests/ and docs/ may include every layer. Prints each offending include; exits 1 if there is one.
set -euo pipefail
cd "$(dirname "$0")/.."

layer_of() {  # the layer number of a path (a source file or the folder part of an include)
  case "$1" in
    solvers/*) echo 1 ;;
    blocks/framework/*) echo 2 ;;
    blocks/*) echo 3 ;;
    plants/*) echo 4 ;;
    diagrams/cli/*) echo 6 ;;
    diagrams/*) echo 5 ;;
    *) echo 0 ;;
  esac
}

violations=0
checked=0
while IFS= read -r file; do
  own=$(layer_of "$file")
  [ "$own" = 0 ] && continue
  while IFS= read -r included; do
    checked=$((checked + 1))
    target=$(layer_of "$included")
    if [ "$target" != 0 ] && [ "$target" -gt "$own" ]; then
      echo "upward include: $file (layer $own) includes \"$included\" (layer $target)"
      violations=$((violations + 1))
    fi
  done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file")
done < <(git ls-files --cached --others --exclude-standard -- 'solvers' 'blocks' 'plants' 'diagrams' |
         grep -E '\.(h|cpp|in)$')

echo "checked $checked includes: $violations upward"
[ "$violations" -eq 0 ]
