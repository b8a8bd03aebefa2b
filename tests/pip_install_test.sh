#!/usr/bin/env bash
# pip install . into a fresh virtual environment (one that sees Debian's
# numpy, setuptools and matplotlib), reusing the build tree BUILD for the
# compiled module; then, from outside the checkout and with no PYTHONPATH:
# the package imports from the environment, its version is the CLI's, its
# type stub is installed, a bad config raises InputError, and the Python
# examples run headless (each writes its figure).
# Usage: tests/pip_install_test.sh SOURCE BUILD BRVEAN_EXE
set -euo pipefail
source_dir=$1 build=$2 exe=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
(cd "$source_dir" && BRVEAN_BUILD_DIR="$build" "$work/venv/bin/pip" install --no-build-isolation --no-deps -q .)
cd "$work"
unset PYTHONPATH
expected=$("$exe" --version | awk '{print $2}')
"$work/venv/bin/python" - "$work/venv" "$expected" <<'PY'
import os, sys
import brvean
venv, expected = sys.argv[1], sys.argv[2]
assert brvean.__file__.startswith(venv), brvean.__file__
assert brvean.__version__ == expected, (brvean.__version__, expected)
package = os.path.dirname(brvean.__file__)
assert os.path.exists(os.path.join(package, "__init__.pyi")) and os.path.exists(os.path.join(package, "py.typed"))
try:
    brvean.load_config({"bridge": {"type": "beam", "span": -1.0}})
    raise SystemExit("a negative span was accepted")
except brvean.InputError as e:
    assert "span" in str(e), e
print("pip-installed brvean %s imports from %s" % (brvean.__version__, package))
PY
for example in speed_sweep calibrate_and_predict identify_vs_truth; do
  MPLBACKEND=Agg "$work/venv/bin/python" "$source_dir/examples/$example.py" "$work/$example.png" > "$work/$example.log"
  [ -s "$work/$example.png" ] || { echo "$example wrote no figure" >&2; exit 1; }
  echo "example $example: ran from the pip-installed package"
done
