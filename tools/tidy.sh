#!/usr/bin/env bash
# tools/tidy.sh [BUILD] [FILE...]: clang-tidy with the project's .clang-tidy on the given files
# (default: every lib/ and apps/ source) using BUILD/compile_commands.json (default build/,
# configured with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON). Prints the findings; exit 1 when there
# are any. CONTRIBUTING.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
tidy=${CLANG_TIDY:-}
if [[ -z "$tidy" ]]; then
  for c in clang-tidy clang-tidy-14; do
    if command -v "$c" >/dev/null 2>&1; then tidy=$c; break; fi
  done
fi
[[ -n "$tidy" ]] || { echo "tidy: clang-tidy not found (apt-get install -y clang-tidy)" >&2; exit 1; }
if [[ ! -f "$build/compile_commands.json" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
fi
if (($# == 0)); then
  mapfile -t files < <(cd "$root" && git ls-files 'lib/*.cpp' 'apps/*.cpp')
  set -- "${files[@]/#/$root/}"
fi
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$tidy" -p "$build" --quiet "$@" >"$out" 2>/dev/null || true
n=$(grep -c ': warning: \|: error: ' "$out" || true)
cat "$out"
echo "tidy: $n finding(s) in $# file(s)"
((n == 0))
