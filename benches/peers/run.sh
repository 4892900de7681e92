#!/usr/bin/env bash
# Times naff against nafflib 2.1.1, sussix, PyNAFF and NAFFlib 1.x on one signal
# (N = 65536, 30 complex terms), interleaved, and prints a table. See README.md here.
#
# Usage: benches/peers/run.sh [ROUNDS [peers.py options, e.g. --skip PyNAFF]]
#        (from anywhere; default 7 rounds)
# Environment: PYTHON (default python3) makes the venvs.
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE are left as the machine sets them.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/target/peers"
rounds="${1:-7}"
shift || true
python="${PYTHON:-python3}"
mkdir -p "$out"
cd "$root"

# 1. The peers, each venv under target/. NAFFlib 1.x shares its normalised PyPI name with
#    nafflib 2.x, so it gets a venv of its own; it builds a C extension against numpy < 2.
if [ ! -x "$out/venv/bin/python" ]; then "$python" -m venv "$out/venv"; fi
"$out/venv/bin/pip" install -q --disable-pip-version-check \
    numpy "nafflib==2.1.1" sussix PyNAFF threadpoolctl
old_python=""
if [ ! -x "$out/venv-old/bin/python" ]; then "$python" -m venv "$out/venv-old"; fi
if "$out/venv-old/bin/pip" install -q --disable-pip-version-check \
        "numpy<2" "setuptools<70" wheel threadpoolctl \
    && "$out/venv-old/bin/pip" install -q --disable-pip-version-check \
        --no-build-isolation "NAFFlib<2"; then
    old_python="$out/venv-old/bin/python"
else
    echo "NAFFlib 1.x did not install; it is left out of the table" >&2
fi

# 2. Our release binary, and the example that times it until `naff decompose` exists.
cargo build --release --quiet --bin naff --example bench_file

# 3. One signal for every tool.
"$out/venv/bin/python" "$here/signal.py" "$out" 65536 30

# 4-5. Time every tool in the same run, interleaved, and print the table.
"$out/venv/bin/python" "$here/peers.py" run "$out" --rounds "$rounds" --terms 30 \
    --naff-bin "$root/target/release/naff" \
    --bench-file "$root/target/release/examples/bench_file" \
    --old-python "$old_python" --json "$out/results.json" "$@"
