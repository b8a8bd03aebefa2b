#!/usr/bin/env bash
# Lists the functions in forward/, inverse/, tools/ and python/ longer than LINES lines
# (clang-tidy's readability-function-size: lines from the opening to the
# closing brace, comments and blank lines included), longest first, and exits
# 1 if any is. Usage: tools/scripts/function_sizes.sh [LINES] [BUILD_DIR]
# (default 120, build/; the build dir needs compile_commands.json, which
# tools/setup.sh exports). CI runs it with the default limit.
set -euo pipefail
cd "$(dirname "$0")/../.."
limit=${1:-120}
build=${2:-build}
[ -f "$build/compile_commands.json" ] || { echo "function_sizes: no $build/compile_commands.json" >&2; exit 2; }
command -v clang-tidy >/dev/null || { echo "function_sizes: clang-tidy not found (Debian package clang-tidy)" >&2; exit 2; }
check() {  # one file: "lines  file:line  name" per function over the limit
  clang-tidy -p "$build" --quiet --checks='-*,readability-function-size' \
    --config="{CheckOptions: [{key: readability-function-size.LineThreshold, value: $limit}]}" "$1" 2>/dev/null |
    awk -v file="$1" '
      /exceeds recommended size/ { match($0, /\x27[^\x27]+\x27/); name = substr($0, RSTART + 1, RLENGTH - 2);
                                   split($0, loc, ":"); line = loc[2] }
      /lines including whitespace/ { match($0, /[0-9]+ lines/); n = substr($0, RSTART, RLENGTH - 6);
                                     printf "%5d  %s:%s  %s\n", n, file, line, name }'
}
export -f check
export build limit
found=$(git ls-files 'forward/*.cpp' 'inverse/*.cpp' 'tools/*.cpp' 'python/*.cpp' | xargs -P "$(nproc)" -I{} bash -c 'check {}' | sort -rn)
if [ -n "$found" ]; then
  echo "functions over $limit lines:"
  echo "$found"
  exit 1
fi
echo "function_sizes: no function in forward/, inverse/, tools/ or python/ over $limit lines"
