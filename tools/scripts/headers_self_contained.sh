#!/usr/bin/env bash
# Compiles each installed public header (forward/include/brvean,
# inverse/include/brvean) alone, as a downstream translation unit's only
# include, and exits 1 naming each that does not compile on its own (a
# missing include of its own). Syntax only; about 30 s here. CI runs it.
set -euo pipefail
cd "$(dirname "$0")/../.."
cxx=${CXX:-g++}
failed=0
for h in forward/include/brvean/*.h inverse/include/brvean/*.h; do
  name=brvean/$(basename "$h")
  if ! out=$(echo "#include \"$name\"" | "$cxx" -std=c++17 -fsyntax-only -x c++ -I forward/include -I inverse/include \
                 -I /usr/include/eigen3 - 2>&1); then
    echo "$name does not compile alone:" >&2
    echo "$out" | head -5 >&2
    failed=1
  fi
done
[ $failed = 0 ] && echo "headers: every public header compiles alone"
exit $failed
