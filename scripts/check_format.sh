#!/usr/bin/env bash
# Fails (and lists the files) if any C++ file of the repository differs from what Debian's clang-format
# makes of it with the repository's .clang-format. Fix with: clang-format -i <files>.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format > /dev/null || { echo "clang-format not found (Debian package clang-format)"; exit 1; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cpp' | grep -v '^build')
drift=()
for file in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$file" > /dev/null 2>&1; then drift+=("$file"); fi
done
echo "$(clang-format --version | head -1): ${#files[@]} files checked, ${#drift[@]} not formatted"
if [ "${#drift[@]}" -gt 0 ]; then
  printf '  %s\n' "${drift[@]}"
  exit 1
fi
