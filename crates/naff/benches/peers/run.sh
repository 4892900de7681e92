#!/usr/bin/env bash
# Times naff against nafflib 2.1.1, sussix, PyNAFF and NAFFlib 1.x, interleaved, and prints
# one table per case. See README.md here. Cases:
#   noiseless   N = 65536, 30 lines, no noise, 30 complex terms asked
#   noisy65536  N = 65536, 10 lines in complex white noise 40 dB below the strongest line,
#               30 terms asked
#   noisy1m     the same at N = 2^20 = 1048576 (PyNAFF and NAFFlib left out: minutes a call)
#
# Usage: benches/peers/run.sh [--case CASE[,CASE...]|all] [ROUNDS [peers.py options]]
#        (from anywhere; by default all three cases, 7 rounds each, 5 for noisy1m)
#        e.g. benches/peers/run.sh --case noisy1m 3
#             benches/peers/run.sh --case noiseless 3 --skip PyNAFF --skip NAFFlib
# Environment: CASE (the same as --case), PYTHON (default python3) makes the venvs,
#   PEERS_SLOW_1M=1 keeps PyNAFF and NAFFlib in noisy1m; NAFF_PREBUILT=DIR times DIR/naff
#   and DIR/examples/bench_file instead of building target/release (see step 2).
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE are left as the machine sets them.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../../.." && pwd)"
out="$root/target/peers"
cases="${CASE:-all}"
if [ "${1:-}" = "--case" ]; then
    cases="${2:?--case needs noiseless, noisy65536, noisy1m or all}"
    shift 2
elif [[ "${1:-}" == --case=* ]]; then
    cases="${1#--case=}"
    shift
fi
[ "$cases" = all ] && cases="noiseless,noisy65536,noisy1m"
IFS=, read -r -a case_list <<< "$cases"
for c in "${case_list[@]}"; do
    case "$c" in
        noiseless|noisy65536|noisy1m) ;;
        *) echo "run.sh: unknown case '$c' (noiseless, noisy65536, noisy1m or all)" >&2; exit 2 ;;
    esac
done
rounds="${1:-}"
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

# 2. Our release binary and examples/bench_file (the naff-warm row), copied to
#    target/peers/bin so that a rebuild of target/release during the run changes nothing.
#    The source they were built from goes to target/peers/bin/SOURCE, for the table header.
source_state() {
    local state
    state="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
    if ! git -C "$root" diff --quiet HEAD -- src Cargo.toml Cargo.lock 2>/dev/null; then
        state+=" + uncommitted src/ changes (diff sha1 $(git -C "$root" diff HEAD -- src \
            Cargo.toml Cargo.lock | sha1sum | cut -c1-12))"
    fi
    echo "$state"
}
#    With NAFF_PREBUILT=DIR (DIR/naff, DIR/examples/bench_file, and optionally DIR/SOURCE
#    naming the source), those binaries are used instead and nothing is built.
mkdir -p "$out/bin"
if [ -n "${NAFF_PREBUILT:-}" ]; then
    cp "$NAFF_PREBUILT/naff" "$NAFF_PREBUILT/examples/bench_file" "$out/bin/"
    if [ -f "$NAFF_PREBUILT/SOURCE" ]; then cp "$NAFF_PREBUILT/SOURCE" "$out/bin/SOURCE"
    else echo "prebuilt binaries from $NAFF_PREBUILT" > "$out/bin/SOURCE"; fi
else
    before="$(source_state)"
    cargo build --release --quiet -p naff-cli --bin naff && cargo build --release --quiet -p naff --example bench_file
    after="$(source_state)"
    cp "$root/target/release/naff" "$root/target/release/examples/bench_file" "$out/bin/"
    if [ "$before" = "$after" ]; then echo "$after" > "$out/bin/SOURCE"
    else echo "$before, changed during the build to $after" > "$out/bin/SOURCE"; fi
fi

for c in "${case_list[@]}"; do
    dir="$out/$c"
    mkdir -p "$dir"
    extra=()
    case "$c" in
        noiseless)
            signal=(65536 30)
            case_rounds="${rounds:-7}" ;;
        noisy65536)
            signal=(65536 10 --snr-db 40)
            extra=(--naff-all-terms)
            case_rounds="${rounds:-7}" ;;
        noisy1m)
            signal=(1048576 10 --snr-db 40)
            extra=(--naff-all-terms)
            if [ "${PEERS_SLOW_1M:-0}" != 1 ]; then extra+=(--skip PyNAFF --skip NAFFlib); fi
            case_rounds="${rounds:-5}" ;;
    esac
    # 3. One signal for every tool.
    "$out/venv/bin/python" "$here/signal.py" "$dir" "${signal[@]}"
    # 4-5. Time every tool in the same run, interleaved, and print the table.
    "$out/venv/bin/python" "$here/peers.py" run "$dir" --case "$c" --rounds "$case_rounds" \
        --terms 30 --naff-bin "$out/bin/naff" --bench-file "$out/bin/bench_file" \
        --old-python "$old_python" --json "$dir/results.json" "${extra[@]}" "$@" \
        | tee "$dir/table.md"
done
