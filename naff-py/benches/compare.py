#!/usr/bin/env python3
"""naff_rs against nafflib 2.1.1 and against the Rust library, side by side, on one core.

Two measurements; the result is one Markdown report (stdout, and ``--out FILE``):

1. Tunes of 2000 particles x 1024 turns, z = x - i*px from 4D Henon orbits
   (Qx = 0.28, Qy = 0.31, no coupling): ``nafflib.multiparticle_tunes(x, px)`` against
   ``naff_rs.compat.nafflib.multiparticle_tunes(x, px)``, plus the engine call the
   compat makes (``naff_rs._naff.fundamental``), ``naff_rs.tunes`` (a one-term
   decomposition with standard errors) and, with two cores, the compat on two threads.
2. One decomposition of N = 65536 samples into 30 terms (the ``noiseless`` signal of
   crates/naff/benches/peers): ``naff_rs.decompose(z, terms=30)`` against the Rust
   example ``bench_file`` (build + decompose in one process, the same work).

Every row is timed once per round, in a rotated order, so that load from other processes
hits all rows alike; the table gives the median over rounds (and the fastest round).

Usage: python naff-py/benches/compare.py [--quick] [--out FILE] [--core N]
                                         [--bench-file PATH]
``bench_file`` must be built first: ``cargo build --release -p naff --example bench_file``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SIGNAL_PY = REPO / "crates" / "naff" / "benches" / "peers" / "signal.py"
BENCH_FILE = REPO / "target" / "release" / "examples" / "bench_file"

# The Henon orbits: x0 = y0 evenly spaced in AMPLITUDES, px0 = py0 = 0. Up to 0.45 every
# orbit is bounded and regular (its tune is well defined: nafflib and naff_rs agree to
# ~1e-11); beyond ~0.5 orbits near the edge of stability have near-degenerate lines.
PARTICLES, TURNS = 2000, 1024
AMPLITUDES = (0.01, 0.45)
QX, QY, COUPLING = 0.28, 0.31, 0.0
N_SAMPLES, N_TERMS = 65536, 30

# glibc malloc settings for the diagnostic decompose row: no trimming of the heap and no
# mmap for blocks below 32 MiB, so that freed memory is reused instead of given back to
# the kernel and faulted in again at the next call.
MALLOC_ENV = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20), "MALLOC_TRIM_THRESHOLD_": str(1 << 30)}
ONE_THREAD_ENV = {
    "RAYON_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="a smoke run: few rounds (< 30 s)")
    p.add_argument("--out", type=Path, help="also write the Markdown report to this file")
    p.add_argument("--core", type=int, help="the core to pin (default: the last allowed one)")
    p.add_argument("--bench-file", type=Path, default=BENCH_FILE, help="the bench_file binary")
    p.add_argument("--worker-decompose", nargs=2, metavar=("NPY", "REPS"), help=argparse.SUPPRESS)
    return p.parse_args()


ARGS = parse_args()
ALLOWED = sorted(os.sched_getaffinity(0))
CORE = ARGS.core if ARGS.core is not None else ALLOWED[-1]
if CORE not in ALLOWED:
    sys.exit(f"compare.py: --core {CORE} is not among the allowed cores {ALLOWED}")
# One thread everywhere, set before numpy, numba or naff_rs start any: rayon's global pool
# reads RAYON_NUM_THREADS when it starts, BLAS at import. Threads inherit the affinity of
# the thread that starts them, so pinning now pins every pool started later.
os.environ.update(ONE_THREAD_ENV)
os.sched_setaffinity(0, {CORE})

import numpy as np  # noqa: E402

import naff_rs  # noqa: E402
from naff_rs import _naff  # noqa: E402


def minor_faults() -> int:
    """Minor page faults of this process so far (memory first touched, or touched again
    after it was given back to the kernel)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def decompose_worker(npy: str, reps: int) -> None:
    """One round of the decompose row in this (fresh) process: the median of ``reps``
    calls after one warm-up call, as JSON on stdout."""
    z = np.load(npy)
    naff_rs.decompose(z, terms=N_TERMS)
    times = []
    faults = minor_faults()
    for _ in range(reps):
        t = time.perf_counter()
        naff_rs.decompose(z, terms=N_TERMS)
        times.append(time.perf_counter() - t)
    faults = (minor_faults() - faults) / reps
    print(json.dumps({"median_s": statistics.median(times), "faults_per_call": faults}))


if ARGS.worker_decompose:
    decompose_worker(ARGS.worker_decompose[0], int(ARGS.worker_decompose[1]))
    sys.exit(0)

import nafflib  # noqa: E402  (after the pinning: numba compiles on this core)

try:
    from naff_rs.compat import nafflib as compat
except ImportError as e:  # the compat module is optional for this script
    compat, COMPAT_MISSING = None, f"{type(e).__name__}: {e}"
else:
    COMPAT_MISSING = None

try:
    from threadpoolctl import threadpool_limits
except ImportError:
    threadpool_limits = None


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------
# The machine and the source
# --------------------------------------------------------------------------------------


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def git_commit() -> str:
    def git(*a):
        return subprocess.run(["git", "-C", str(REPO), *a], capture_output=True, text=True).stdout.strip()

    rev = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", "crates", "naff-py")
    return rev + (" + uncommitted changes in crates/ or naff-py/" if dirty else "")


def mtime(path) -> str:
    try:
        return time.strftime("%Y-%m-%d %H:%M", time.localtime(Path(path).stat().st_mtime))
    except OSError:
        return "?"


def version(dist: str) -> str:
    from importlib.metadata import PackageNotFoundError, version as v

    try:
        return v(dist)
    except PackageNotFoundError:
        return "?"


def loadavg() -> str:
    try:
        return Path("/proc/loadavg").read_text().split()[0]
    except OSError:
        return "?"


# --------------------------------------------------------------------------------------
# Timing
# --------------------------------------------------------------------------------------


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def rounds(rows: dict, n_rounds: int, label: str) -> dict:
    """Every row once per round, the order rotated each round: ``{name: [seconds]}``.
    A row's function returns its own time (``timed`` around a call, or a time read from
    a subprocess)."""
    names = list(rows)
    out = {k: [] for k in names}
    for r in range(n_rounds):
        k = r % len(names)
        for name in names[k:] + names[:k]:
            out[name].append(rows[name]())
        log(f"  {label}: round {r + 1}/{n_rounds}")
    return out


def median(xs):
    return statistics.median(xs)


# --------------------------------------------------------------------------------------
# 1. Tunes of Henon orbits
# --------------------------------------------------------------------------------------


def henon_4d(x, px, y, py, qx, qy, coupling, num_turns):
    """nafflib.henon_map_4D over all particles at once: (particles, turns) arrays.

    The same map, z1 = x - i*px, z2 = y - i*py, per turn:
    z1 <- e^{2 pi i Qx} (z1 - i/4 ((z1 + conj z1)^2 - coupling (z2 + conj z2)^2)),
    z2 <- e^{2 pi i Qy} (z2 + i/2 coupling (z1 + conj z1)(z2 + conj z2)).
    """
    z1 = np.empty((len(x), num_turns), dtype=np.complex128)
    z2 = np.empty_like(z1)
    z1[:, 0] = np.asarray(x) - 1j * np.asarray(px)
    z2[:, 0] = np.asarray(y) - 1j * np.asarray(py)
    r1, r2 = np.exp(2j * np.pi * qx), np.exp(2j * np.pi * qy)
    for n in range(num_turns - 1):
        a, b = z1[:, n], z2[:, n]
        s1, s2 = a + np.conj(a), b + np.conj(b)
        z1[:, n + 1] = r1 * (a - 0.25j * (s1**2 - coupling * s2**2))
        z2[:, n + 1] = r2 * (b + 0.5j * coupling * s1 * s2)
    return z1.real.copy(), -z1.imag, z2.real.copy(), -z2.imag


def henon_orbits(particles, turns):
    r = np.linspace(*AMPLITUDES, particles)
    zero = np.zeros(particles)
    x, px, _, _ = henon_4d(r, zero, r, zero, QX, QY, COUPLING, turns)
    if not (np.isfinite(x).all() and np.isfinite(px).all()):
        sys.exit("compare.py: a Henon orbit is not finite: lower AMPLITUDES")
    # Against nafflib's own map, on the first, a middle and the last particle.
    worst = 0.0
    for i in (0, particles // 2, particles - 1):
        ref = nafflib.henon_map_4D(r[i], 0.0, r[i], 0.0, QX, QY, COUPLING, turns)
        worst = max(worst, np.max(np.abs(x[i] - ref[0])), np.max(np.abs(px[i] - ref[1])))
    scale = max(np.abs(x).max(), np.abs(px).max())
    if worst > 1e-12 * scale * turns:
        sys.exit(f"compare.py: the vectorised Henon map differs from nafflib's by {worst:.2e}")
    return np.ascontiguousarray(x), np.ascontiguousarray(px), worst, scale


def measure_tunes(n_rounds):
    log(f"tunes: {PARTICLES} Henon orbits x {TURNS} turns")
    x, px, henon_err, scale = henon_orbits(PARTICLES, TURNS)

    nafflib.multiparticle_tunes(x[:4], px[:4])  # numba's JIT, compiled once
    calls = {
        "nafflib.multiparticle_tunes(x, px)": lambda: nafflib.multiparticle_tunes(x, px),
    }
    if compat is not None:
        calls["naff_rs.compat.nafflib.multiparticle_tunes(x, px)"] = (
            lambda: compat.multiparticle_tunes(x, px)
        )
    calls["naff_rs._naff.fundamental(x, px, 2, 2, 1, False)"] = (
        lambda: _naff.fundamental(x, px, 2, 2, 1, False)[0]
    )
    calls["naff_rs.tunes(x, px, window_order=2, n_threads=1)"] = (
        lambda: naff_rs.tunes(x, px, window_order=2, n_threads=1)
    )
    # Where the compat's time goes: the numpy work of its wrapper (z = x − i·px, then a
    # copy of the selected rows) and the engine on a ready z; and the engine without the
    # zero padding of its coarse FFT (nafflib pads none; the engine's default is 2).
    z = x - 1j * px
    every_row = np.arange(PARTICLES)
    diagnostics = {
        "numpy: z = x − 1j·px": lambda: x - 1j * px,
        "numpy: z[np.arange(particles)] (a copy)": lambda: z[every_row],
        "naff_rs._naff.fundamental(z, None, 2, 2, 1, False)": (
            lambda: _naff.fundamental(z, None, 2, 2, 1, False)[0]
        ),
        "naff_rs._naff.fundamental(x, px, 2, 1, 1, False)": (
            lambda: _naff.fundamental(x, px, 2, 1, 1, False)[0]
        ),
    }

    # The first call of every row is its warm-up, and gives the tunes compared.
    tunes = {name: f() for name, f in calls.items()}
    for name, f in diagnostics.items():
        q = f()
        if name.startswith("naff_rs"):
            tunes[name] = q
    rows = {name: (lambda f=f: timed(f)) for name, f in {**calls, **diagnostics}.items()}
    times = rounds(rows, n_rounds, "tunes")

    two = None
    others = [c for c in ALLOWED if c != CORE]
    if others:
        # Two threads on two cores: the pool of two is started (once, by its first call)
        # while this thread may run on both, so its threads may too.
        pair = {CORE, others[0]}
        os.sched_setaffinity(0, pair)
        try:
            if compat is not None:
                name = "naff_rs.compat.nafflib.multiparticle_tunes(x, px, processes=2)"
                f = lambda: compat.multiparticle_tunes(x, px, processes=2)  # noqa: E731
            else:
                name = "naff_rs._naff.fundamental(x, px, 2, 2, 2, False)"
                f = lambda: _naff.fundamental(x, px, 2, 2, 2, False)[0]  # noqa: E731
            tunes[name] = f()
            two = (name, rounds({name: lambda: timed(f)}, n_rounds, "tunes, 2 threads")[name], sorted(pair))
        finally:
            os.sched_setaffinity(0, {CORE})

    reference = tunes["nafflib.multiparticle_tunes(x, px)"]
    return dict(
        times=times,
        tunes=tunes,
        reference=reference,
        diagnostics=list(diagnostics),
        two=two,
        henon_err=henon_err,
        scale=scale,
    )


# --------------------------------------------------------------------------------------
# 2. One decomposition, Python against Rust
# --------------------------------------------------------------------------------------


def run_bench_file(csv, reps):
    out = subprocess.run(
        [str(ARGS.bench_file), str(csv), "--terms", str(N_TERMS), "--reps", str(reps)],
        capture_output=True, text=True, check=True,
    ).stdout
    return json.loads(out)


def measure_decompose(n_rounds, reps, workdir):
    log(f"decompose: N = {N_SAMPLES}, {N_TERMS} terms")
    if not ARGS.bench_file.is_file():
        sys.exit(
            f"compare.py: {ARGS.bench_file} not found: build it with "
            "`cargo build --release -p naff --example bench_file`"
        )
    subprocess.run(
        [sys.executable, str(SIGNAL_PY), str(workdir), str(N_SAMPLES), str(N_TERMS)],
        check=True, stdout=subprocess.DEVNULL,
    )
    csv, npy = workdir / "signal.csv", workdir / "signal.npy"
    z = np.load(npy)
    assert z.dtype == np.complex128 and z.flags.c_contiguous  # no copy in the call
    truth = np.array(json.loads((workdir / "truth.json").read_text())["frequencies_cycles"])

    py_d = naff_rs.decompose(z, terms=N_TERMS)  # warm-up, and the terms compared
    rust = {}

    def rust_round(key):
        def f():
            if not rust or key == "median_s":
                rust["last"] = run_bench_file(csv, reps)
            return rust["last"][key]
        return f

    faults = {"fresh": [], "malloc": [], "here": []}

    def here_round():
        before = minor_faults()
        ts = [timed(lambda: naff_rs.decompose(z, terms=N_TERMS)) for _ in range(reps)]
        faults["here"].append((minor_faults() - before) / reps)
        return median(ts)

    def worker_round(key, extra_env):
        def f():
            env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
            out = subprocess.run(
                [sys.executable, __file__, "--core", str(CORE), "--worker-decompose", str(npy), str(reps)],
                capture_output=True, text=True, check=True, env={**env, **extra_env},
            ).stdout
            j = json.loads(out)
            faults[key].append(j["faults_per_call"])
            return j["median_s"]
        return f

    call = f"`naff_rs.decompose(z, terms={N_TERMS})`"
    names = {
        "rust": "Rust `bench_file`: build + decompose",
        "rust_decompose": "Rust `bench_file`: decompose alone (plan built outside the clock)",
        "fresh": f"Python {call}, in a fresh process",
        "malloc": f"Python {call}, in a fresh process, glibc malloc without trim (diagnostic)",
        "here": f"Python {call}, in this process after measurement 1 (diagnostic)",
    }
    # bench_file's two numbers come from one process per round: the "decompose alone"
    # row reads the run of its "build + decompose" row, so those two stay adjacent.
    rows = {
        names["rust"]: rust_round("median_s"),
        names["rust_decompose"]: rust_round("median_decompose_s"),
        names["fresh"]: worker_round("fresh", {}),
        names["malloc"]: worker_round("malloc", MALLOC_ENV),
        names["here"]: here_round,
    }
    times = {k: [] for k in rows}
    order = [[names["rust"], names["rust_decompose"]], [names["fresh"]], [names["malloc"]], [names["here"]]]
    for r in range(n_rounds):
        k = r % len(order)
        for group in order[k:] + order[:k]:
            for name in group:
                times[name].append(rows[name]())
        log(f"  decompose: round {r + 1}/{n_rounds}")

    rs_f = np.array(rust["last"]["frequencies_cycles"])
    py_f = np.asarray(py_d.frequency_cycles)
    return dict(
        times=times,
        names=names,
        rust_terms=len(rs_f),
        py_terms=len(py_f),
        max_df=float(np.max(np.abs(py_f - rs_f))) if len(py_f) == len(rs_f) else float("nan"),
        max_df_truth=float(np.max(np.abs(np.sort(py_f) - np.sort(truth)))) if len(py_f) == len(truth) else float("nan"),
        py_stop=py_d.stop_reason,
        faults={k: median(v) for k, v in faults.items()},
        reps=reps,
    )


# --------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------


def fmt_s(s):
    return f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.3f} s"


def report(tun, dec, n_tunes, n_dec, command, load_start, load_end, elapsed) -> str:
    L = []
    L.append("## naff_rs against nafflib and against Rust, one core")
    L.append("")
    L.append(f"- Command: `{command}` ({elapsed:.0f} s, load average {load_start} at start, {load_end} at end)")
    L.append(f"- CPU: {cpu_model()}; pinned to core {CORE} of {ALLOWED}; `RAYON_NUM_THREADS=1`, "
             "`OMP/OPENBLAS/MKL/NUMBA_NUM_THREADS=1`"
             + ("" if threadpool_limits is None else ", threadpoolctl"))
    L.append(f"- Python {platform.python_version()}, numpy {np.__version__}, nafflib {version('nafflib')}, "
             f"naff_rs {naff_rs.__version__} (extension built {mtime(_naff.__file__)})")
    L.append(f"- Source: commit {git_commit()}; `bench_file` built {mtime(ARGS.bench_file)}")
    L.append("")

    # 1. tunes
    times, ref = tun["times"], tun["reference"]
    base = median(times["nafflib.multiparticle_tunes(x, px)"])
    L.append(f"### 1. Tunes of {PARTICLES} particles × {TURNS} turns ({n_tunes} rounds)")
    L.append("")
    L.append(f"z = x − i·px from 4D Hénon orbits (Qx = {QX}, Qy = {QY}, coupling {COUPLING:g}), "
             f"x0 = y0 in [{AMPLITUDES[0]}, {AMPLITUDES[1]}], px0 = py0 = 0: all finite, "
             f"|x|, |px| ≤ {tun['scale']:.3f}; tunes {ref.min():.5f} to {ref.max():.5f}. "
             f"The vectorised map matches `nafflib.henon_map_4D` to {tun['henon_err']:.1e}.")
    L.append("")
    L.append("| call | median | fastest | per particle | nafflib / this | max \\|Δq\\| vs nafflib |")
    L.append("|---|---:|---:|---:|---:|---:|")

    def tune_row(name, ts, tag=""):
        m = median(ts)
        q = tun["tunes"].get(name)
        dq = "" if q is None else f"{np.max(np.abs(np.asarray(q) - ref)):.1e}"
        ratio = "" if q is None else f"{base / m:.1f}×"
        L.append(f"| `{name}`{tag} | {fmt_s(m)} | {fmt_s(min(ts))} | {m / PARTICLES * 1e6:.1f} µs "
                 f"| {ratio} | {dq} |")

    for name, ts in times.items():
        if name not in tun["diagnostics"]:
            tune_row(name, ts)
    if tun["two"] is not None:
        name, ts, pair = tun["two"]
        tune_row(name, ts, f" (2 threads, cores {pair})")
    for name in tun["diagnostics"]:
        tune_row(name, times[name], " (diagnostic)")
    L.append("")
    if COMPAT_MISSING:
        L.append(f"`naff_rs.compat.nafflib` could not be imported ({COMPAT_MISSING}): "
                 "the engine call it would make is timed instead.")
        L.append("")

    # 2. decompose
    t, nm = dec["times"], dec["names"]
    rust = median(t[nm["rust"]])
    L.append(f"### 2. One decomposition, N = {N_SAMPLES}, {N_TERMS} terms ({n_dec} rounds × {dec['reps']} calls)")
    L.append("")
    L.append("The `noiseless` signal of `crates/naff/benches/peers` (complex128, C-contiguous: no copy). "
             "Each round's time is the median of its calls, after a warm-up; every row plans and "
             "decomposes in each call except `decompose alone`.")
    L.append("")
    L.append("| call | median | fastest | vs Rust build + decompose | page faults per call |")
    L.append("|---|---:|---:|---:|---:|")
    for key in ("rust", "rust_decompose", "fresh", "malloc", "here"):
        ts = t[nm[key]]
        m = median(ts)
        rel = "—" if key == "rust" else f"{(m / rust - 1) * 100:+.1f} %"
        fl = f"{dec['faults'][key]:.0f}" if key in dec["faults"] else ""
        L.append(f"| {nm[key]} | {fmt_s(m)} | {fmt_s(min(ts))} | {rel} | {fl} |")
    L.append("")
    L.append("Page faults: minor faults per call from `getrusage` (a page, usually 4 KiB, mapped "
             "afresh: memory touched for the first time, or again after malloc gave it back to "
             "the kernel). The malloc row runs with "
             + ", ".join(f"`{k}={v}`" for k, v in MALLOC_ENV.items())
             + "; the last row runs after measurement 1, whose freed 32 MB arrays have raised "
             "glibc's own mmap and trim thresholds.")
    L.append("")
    L.append(f"Terms: Python {dec['py_terms']} ({dec['py_stop']}), Rust {dec['rust_terms']}; "
             f"max |Δf| Python vs Rust {dec['max_df']:.1e} cycles/sample, "
             f"vs the signal's true frequencies {dec['max_df_truth']:.1e}.")
    L.append("")
    return "\n".join(L)


def main():
    start = time.perf_counter()
    load_start = loadavg()
    n_tunes, n_dec, reps = (3, 3, 5) if ARGS.quick else (11, 11, 15)
    limits = threadpool_limits(1) if threadpool_limits is not None else None
    try:
        tun = measure_tunes(n_tunes)
        with tempfile.TemporaryDirectory(prefix="naff-py-bench-") as d:
            dec = measure_decompose(n_dec, reps, Path(d))
    finally:
        if limits is not None:
            limits.unregister()
    command = "python naff-py/benches/compare.py" + " ".join([""] + sys.argv[1:])
    text = report(tun, dec, n_tunes, n_dec, command, load_start, loadavg(), time.perf_counter() - start)
    print(text)
    if ARGS.out:
        ARGS.out.write_text(text + "\n")
        log(f"wrote {ARGS.out}")


if __name__ == "__main__":
    main()
