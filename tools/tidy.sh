#!/usr/bin/env bash
# tools/tidy.sh [-j N] [--changed BASE] [BUILD] [FILE...]: clang-tidy with the project's
# .clang-tidy on the given files (default: every lib/, apps/ and bench/ source in BUILD's
# compile_commands.json) using BUILD/compile_commands.json (default build/, configured with
# -DCMAKE_EXPORT_COMPILE_COMMANDS=ON). Prints each finding once (a header seen through the
# layers' include trees, build/lib/layers/<layer>/ocslam/..., is named by its lib/ path) and
# exits 1 when there are any. CONTRIBUTING.md.
#
#   -j N            run N clang-tidy processes at once (default 1)
#   --changed BASE  only the sources changed since the commit BASE (committed, staged, unstaged
#                   or untracked), and the sources that include a changed header directly
#   --list          print the sources it would check, and stop
#
# A full run costs 8-9 CPU minutes (about 100 files, each parsed with Eigen and Ceres, on an
# EPYC at 2.1 GHz): 4-5 minutes with -j 2 on two idle cores, 25 on a loaded shared machine. To
# check what a change touches before a commit: `tools/tidy.sh -j 2 --changed BASE`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=1
base=""
list=0
while (($# > 0)); do
  case "$1" in
    -j) jobs=$2; shift 2 ;;
    -j*) jobs=${1#-j}; shift ;;
    --changed) base=$2; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "tidy: -j needs a positive count" >&2; exit 2; }
build=${1:-$root/build}
shift || true
build=$(cd "$build" 2>/dev/null && pwd) || { echo "tidy: no build folder '$build'" >&2; exit 2; }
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

# The sources the build compiles (a bench or fuzz target that is not configured has none).
mapfile -t compiled < <(grep -o '"file": *"[^"]*"' "$build/compile_commands.json" |
  sed 's/"file": *"\(.*\)"/\1/' | grep -E "^$root/(lib|apps|bench)/" | sort -u)

if (($# == 0)); then
  if [[ -n "$base" ]]; then
    git -C "$root" rev-parse --verify --quiet "$base^{commit}" >/dev/null ||
      { echo "tidy: --changed: no commit '$base'" >&2; exit 2; }
    mapfile -t changed < <(cd "$root" && { git diff --name-only "$base" -- lib apps bench;
      git ls-files --others --exclude-standard -- lib apps bench; } | sort -u)
    wanted=()
    for f in "${changed[@]}"; do
      case "$f" in
        *.cpp) wanted+=("$root/$f") ;;
        *.h)
          # The sources that include it: "ocslam/<layer>/<name>.h" from lib/, "<name>.h" in bench/.
          inc=${f#lib/}
          [[ "$f" == bench/* ]] && inc=${f#bench/}
          mapfile -t users < <(grep -lF "#include \"$inc\"" "${compiled[@]}" 2>/dev/null || true)
          wanted+=("${users[@]}") ;;
      esac
    done
    mapfile -t files < <(printf '%s\n' "${wanted[@]}" | grep -v '^$' | sort -u |
      grep -Fx -f <(printf '%s\n' "${compiled[@]}") || true)
  else
    files=("${compiled[@]}")
  fi
  set -- "${files[@]}"
fi
if ((list)); then
  (($# == 0)) || printf '%s\n' "$@"
  exit 0
fi
if (($# == 0)); then
  echo "tidy: no source to check"
  exit 0
fi

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# One clang-tidy per file, N at once; each writes its own report, joined in file order below.
i=0
for f in "$@"; do
  printf '%s\0%s\0' "$f" "$out/$(printf '%05d' $i)"
  i=$((i + 1))
done | xargs -0 -n 2 -P "$jobs" sh -c '"$0" -p "$1" --quiet --extra-arg=-Wno-unknown-warning-option "$2" >"$3" 2>/dev/null || true' \
  "$tidy" "$build"
# A finding is its "file:line:col: warning|error:" line and the lines up to the next one; a
# header's finding is printed once, under its lib/ path.
cat "$out"/* | sed "s|$build/lib/layers/[^/]*/ocslam/|$root/lib/ocslam/|" >"$out/all"
awk '/^[^ ]+:[0-9]+:[0-9]+: (warning|error): / { keep = !seen[$0]++ } keep' "$out/all"
n=$( (grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error): ' "$out/all" || true) | sort -u | wc -l)
echo "tidy: $n finding(s) in $# file(s)"
((n == 0))
