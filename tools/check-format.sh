#!/usr/bin/env bash
# tools/check-format.sh: fails (exit 1, the files named) when a C++ file of the project is not
# formatted as .clang-format says. The files are git's tracked ones under apps/ bench/ fuzz/
# lib/ tests/ (every *.h and *.cpp there when this is not a git checkout). CONTRIBUTING.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
fmt=${CLANG_FORMAT:-}
if [[ -z "$fmt" ]]; then
  for c in clang-format clang-format-14; do
    if command -v "$c" >/dev/null 2>&1; then fmt=$c; break; fi
  done
fi
if [[ -z "$fmt" ]]; then
  echo "check-format: clang-format not found (Debian: apt-get install -y clang-format)" >&2
  exit 1
fi
dirs=(apps bench fuzz lib tests)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- "${dirs[@]/%//*.cpp}" "${dirs[@]/%//*.h}")
else
  mapfile -t files < <(find "${dirs[@]}" -name '*.cpp' -o -name '*.h' | sort)
fi
bad=()
for f in "${files[@]}"; do
  [[ -f "$f" ]] || continue
  if ! "$fmt" --dry-run -Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if ((${#bad[@]})); then
  echo "check-format: ${#bad[@]} file(s) not clang-formatted (run: $fmt -i FILE):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files clang-formatted ($("$fmt" --version | head -1))"
