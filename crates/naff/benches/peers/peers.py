#!/usr/bin/env python3
"""Times naff against its Python peers on one signal, interleaved, and prints a table.

Driver:  peers.py run SIGNAL_DIR [--case NAME] [--rounds R] [--terms K] [--naff-bin PATH]
                      [--bench-file PATH] [--old-python PATH] [--json OUT]
                      [--skip TOOL ...] [--naff-all-terms]
Worker:  peers.py worker TOOL SIGNAL_DIR K   (used by the driver; one process per peer)

Each peer runs in its own persistent worker process (NAFFlib 1.x lives in a second venv,
since it shares its PyPI name with nafflib 2.x). Every round times each tool once, in a
rotated order, so that load from other processes on the machine hits all tools alike; the
table reports medians over the rounds. A peer's time is the wall time of its one library
call (window, FFT search, refinement, subtraction: everything), measured in its worker
with time.perf_counter. naff's time is build + decompose, measured inside the release
binary (`naff decompose --timings`, or examples/bench_file if that CLI fails), so process
start and CSV parsing are excluded for naff as interpreter start and .npy loading are for
the peers. naff rows, each one decomposition per fresh process, run 3 times per round (the
round's time is their median):
  naff         --stability off: no model-error estimate, like the peers. The ratios use it.
  naff-window  --stability window, the CLI's default (about one more decomposition).
  naff-snr0    --stability off --min-snr 0 (with --naff-all-terms): no significance stop,
               so naff extracts all K terms, as the peers do, even on noise.
  naff-warm    examples/bench_file --reps 5: the median of 5 in-process runs through the
               library (whose default is stability off), like a library user decomposing
               many series.

Accuracy: for each true line, the nearest reported frequency (cycles/sample, wrapped to
[-1/2, 1/2)); the table gives the largest such error over the true lines, and how many
were found within 1e-6 cycles/sample. When truth.json describes noise, the errors are also
given in units of each line's Cramer-Rao bound (signal.py). "ratio to naff" divides the
medians; "per-round ratio" is the median over rounds of (tool time / naff time in the
same round).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

# Tool name -> (settings shown in the table, whether it needs the NAFFlib 1.x venv).
PEERS = {
    "nafflib": ("nafflib 2.x harmonics, Hann window_order=2", False),
    "sussix": ("sussix NAFF, Hann_order=2", False),
    "PyNAFF": ("PyNAFF naff, window=1, turns=N-1 (rounded to a multiple of 6)", False),
    "NAFFlib": ("NAFFlib 1.x get_tunes_all, order=2, interpolation=0", True),
}


# ---------------------------------------------------------------------------------------
# Worker side: one peer, one signal, time one call per "run" line on stdin.


def peer_call(tool, z, terms):
    """Runs one decomposition; returns (frequencies_cycles, amplitudes) as numpy arrays."""
    if tool == "nafflib":
        import nafflib

        amps, freqs = nafflib.harmonics(z, num_harmonics=terms, window_order=2)
        return np.asarray(freqs), np.abs(amps)
    if tool == "sussix":
        import sussix

        # sussix analyses z = x - i*px, so px = -Im z gives back our z. Hann_order=2 is
        # its best here: as accurate as any order and fastest (p=1 is 1e3x less accurate).
        table = sussix.NAFF(z.real, -z.imag, number_of_harmonics=terms, Hann_order=2)
        return table["frequency"].to_numpy(), np.abs(table["amplitude"].to_numpy())
    if tool == "PyNAFF":
        import PyNAFF

        rows = PyNAFF.naff(
            z, turns=len(z) - 1, nterms=terms, window=1, getFullSpectrum=True, warnings=False
        )
        return rows[:, 1], rows[:, 2]
    if tool == "NAFFlib":
        import NAFFlib

        freqs, amps = NAFFlib.get_tunes_all(z, terms, 2, 0)
        return np.asarray(freqs), np.abs(amps)
    raise ValueError(f"unknown tool {tool}")


def tool_version(tool):
    import importlib.metadata as metadata

    return metadata.version(tool)


def worker(tool, signal_dir, terms):
    try:
        z = np.load(os.path.join(signal_dir, "signal.npy"))
        peer_call(tool, z[:4096], min(terms, 4))  # imports, JIT, first-call costs
        info = {"ready": True, "version": tool_version(tool), "numpy": np.__version__}
        try:
            import threadpoolctl

            info["blas"] = [
                f"{p.get('internal_api')} {p.get('version')} {p.get('architecture')} "
                f"threads={p.get('num_threads')}"
                for p in threadpoolctl.threadpool_info()
            ]
        except ImportError:
            pass
    except Exception as exc:  # report why the peer is unavailable, then quit
        print(json.dumps({"ready": False, "error": f"{type(exc).__name__}: {exc}"}), flush=True)
        return
    print(json.dumps(info), flush=True)
    for line in sys.stdin:
        if line.strip() != "run":
            break
        start = time.perf_counter()
        freqs, amps = peer_call(tool, z, terms)
        seconds = time.perf_counter() - start
        print(
            json.dumps(
                {
                    "seconds": seconds,
                    "frequencies_cycles": np.real(freqs).tolist(),
                    "amplitudes": np.real(amps).tolist(),
                }
            ),
            flush=True,
        )


# ---------------------------------------------------------------------------------------
# Driver side.


class PeerProcess:
    def __init__(self, tool, python, signal_dir, terms):
        self.name = tool
        self.settings = PEERS[tool][0]
        self.proc = subprocess.Popen(
            [python, os.path.abspath(__file__), "worker", tool, signal_dir, str(terms)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        line = self.proc.stdout.readline()
        self.info = json.loads(line) if line else {"ready": False, "error": "worker died"}
        self.ready = self.info.get("ready", False)
        self.version = self.info.get("version", "?")

    def run(self):
        self.proc.stdin.write("run\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.close()
            self.proc.wait(timeout=30)


class NaffProcess:
    """Our release binary, one decomposition per process (as a CLI user runs it):
    `naff decompose ... --stability off` (or another `cli_extra`) when that works, else
    examples/bench_file --reps 1. With `warm_reps`, it is examples/bench_file instead,
    reporting the median of that many in-process runs (warm caches and allocator, as in the
    criterion benches). bench_file calls the library, whose default is Stability::Off."""

    def __init__(self, naff_bin, bench_file, signal_dir, terms, warm_reps=None, name=None,
                 cli_extra=("--stability", "off"), fallback=True):
        self.name = name or ("naff" if warm_reps is None else "naff-warm")
        self.version = "this crate"
        self.ready = True
        self.info = {}
        self.error = None
        csv_path = os.path.join(signal_dir, "signal.csv")
        cli = [naff_bin, "decompose", csv_path, "--re", "re", "--im", "im", "--dt", "1"]
        cli += ["--terms", str(terms), "--format", "json", "--timings", "--quiet"]
        cli += list(cli_extra)
        self.mode = None
        if warm_reps is None and os.path.exists(naff_bin):
            probe = subprocess.run(cli, capture_output=True, text=True, env=single_thread_env())
            if probe.returncode == 0 and "decompose:" in probe.stderr:
                self.mode, self.command = "cli", cli
            else:
                self.error = (f"`naff decompose {' '.join(cli_extra)}` failed "
                              f"(exit {probe.returncode}): {probe.stderr.strip()[:300]}")
        if self.mode is None:
            if not fallback:
                self.ready = False
                return
            if not os.path.exists(bench_file):
                raise SystemExit(f"neither `{naff_bin} decompose` nor {bench_file} works")
            self.mode = "bench_file"
            reps = str(warm_reps or 1)
            self.command = [bench_file, csv_path, "--terms", str(terms), "--reps", reps]
        flags = " ".join(cli_extra)
        if self.mode == "cli":
            self.settings = (f"naff decompose --timings {flags}: build+decompose, "
                             "one per process, Hann p=1")
        elif warm_reps is None:
            self.settings = ("examples/bench_file --reps 1: build+decompose, one per process, "
                             "Hann p=1, library defaults (stability off)")
        else:
            self.settings = (
                f"examples/bench_file --reps {warm_reps}: median of {warm_reps} in-process "
                "build+decompose runs, Hann p=1, library defaults (stability off)"
            )

    def run(self):
        # naff takes ~1/30 of a peer's time, so one scheduler time slice lost to another
        # process on this shared machine weighs 30x more on it; the median of 3 runs per
        # round evens that out (each run is still a fresh process).
        runs = [self.run_once() for _ in range(3)]
        runs.sort(key=lambda r: r["seconds"])
        return runs[1]

    def run_once(self):
        out = subprocess.run(
            self.command, capture_output=True, text=True, check=True, env=single_thread_env()
        )
        if self.mode == "cli":
            seconds = next(
                float(line.split(":", 1)[1])
                for line in out.stderr.splitlines()
                if line.startswith("decompose:")
            )
            doc = json.loads(out.stdout)
            doc = doc[0] if isinstance(doc, list) else doc
            freqs = [t["frequency_cycles"] for t in doc["terms"]]
            amps = [t["amplitude"] for t in doc["terms"]]
            stop = doc.get("stop_reason", {})
            return {"seconds": seconds, "frequencies_cycles": freqs, "amplitudes": amps,
                    "stop_reason": stop.get("code"), "stop_text": stop.get("text"),
                    "stability": doc.get("stability")}
        doc = json.loads(out.stdout)
        doc["seconds"] = doc["median_s"]
        return doc

    def close(self):
        pass


def single_thread_env():
    env = dict(os.environ)
    env["RAYON_NUM_THREADS"] = "1"
    return env


def accuracy(result, truth):
    """Nearest reported frequency to each true line (wrapped to [-1/2, 1/2)). With noise,
    errors are also given in units of each line's Cramer-Rao bound (truth.json)."""
    found = np.asarray(result["frequencies_cycles"], dtype=np.float64)
    amps = np.asarray(result["amplitudes"], dtype=np.float64)
    noise = truth.get("noise")
    acc = {"terms_returned": int(found.size), "max_frequency_error_cycles": 0.0,
           "lines_matched": 0, "max_relative_amplitude_error": 0.0}
    if noise:
        acc.update(max_frequency_error_crb=0.0, rms_frequency_error_crb=0.0,
                   max_amplitude_error_crb=0.0)
    matched_terms, crb_sq = set(), []
    for k, (f, a) in enumerate(zip(truth["frequencies_cycles"], truth["amplitudes"])):
        if found.size == 0:
            acc["max_frequency_error_cycles"] = np.inf
            continue
        d = (found - f + 0.5) % 1.0 - 0.5
        i = int(np.argmin(np.abs(d)))
        err = abs(d[i])
        acc["max_frequency_error_cycles"] = max(acc["max_frequency_error_cycles"], err)
        if noise:
            ratio = err / noise["crb_frequency_cycles"][k]
            crb_sq.append(ratio * ratio)
            acc["max_frequency_error_crb"] = max(acc["max_frequency_error_crb"], ratio)
        if err < 1e-6:
            acc["lines_matched"] += 1
            matched_terms.add(i)
            acc["max_relative_amplitude_error"] = max(
                acc["max_relative_amplitude_error"], abs(amps[i] - a) / a)
            if noise:
                acc["max_amplitude_error_crb"] = max(
                    acc["max_amplitude_error_crb"], abs(amps[i] - a) / noise["crb_amplitude"][k])
    if noise and crb_sq:
        acc["rms_frequency_error_crb"] = float(np.sqrt(np.mean(crb_sq)))
    # Reported terms that are none of the true lines (noise peaks, or splinters of a line).
    acc["extra_terms"] = int(found.size) - len(matched_terms)
    return acc


def git_state(naff_bin=None):
    """The source naff was built from: target/peers/bin/SOURCE, written by run.sh at build
    time, or else the repository's state now."""
    if naff_bin:
        recorded = os.path.join(os.path.dirname(os.path.abspath(naff_bin)), "SOURCE")
        if os.path.exists(recorded):
            with open(recorded) as fh:
                return fh.read().strip()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))))
    try:
        rev = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--", "src"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + (" + uncommitted src/ changes" if dirty else "") + " (at run time)"
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def drive(args):
    with open(os.path.join(args.signal_dir, "truth.json")) as fh:
        truth = json.load(fh)
    terms = args.terms
    noise = truth.get("noise")
    tools = [NaffProcess(args.naff_bin, args.bench_file, args.signal_dir, terms)]
    skipped = []
    extra_naff = [("naff-window", ("--stability", "window"))]
    if args.naff_all_terms:
        extra_naff.append(("naff-snr0", ("--stability", "off", "--min-snr", "0")))
    if tools[0].mode == "cli":
        for name, flags in extra_naff:
            row = NaffProcess(args.naff_bin, args.bench_file, args.signal_dir, terms,
                              name=name, cli_extra=flags, fallback=False)
            if row.ready:
                tools.append(row)
            else:
                skipped.append((name, row.error))
    else:
        skipped.append(("naff-window", tools[0].error or "`naff decompose` unavailable"))
    if os.path.exists(args.bench_file):
        tools.append(
            NaffProcess(args.naff_bin, args.bench_file, args.signal_dir, terms, warm_reps=5)
        )
    for tool, (_, old_venv) in PEERS.items():
        if tool in args.skip:
            skipped.append((tool, "--skip"))
            continue
        python = args.old_python if old_venv else sys.executable
        if not python or not os.path.exists(python):
            skipped.append((tool, "its venv is missing (pip install failed?)"))
            continue
        peer = PeerProcess(tool, python, args.signal_dir, terms)
        if peer.ready:
            tools.append(peer)
        else:
            skipped.append((tool, peer.info.get("error")))
            peer.close()
    times = {t.name: [] for t in tools}
    last = {}
    started = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
    load_before = os.getloadavg()
    for r in range(args.rounds):
        order = tools[r % len(tools):] + tools[: r % len(tools)]
        for tool in order:
            result = tool.run()
            times[tool.name].append(result["seconds"])
            last[tool.name] = result
        print(
            f"round {r + 1}/{args.rounds}: "
            + ", ".join(f"{t.name} {times[t.name][-1]:.4f} s" for t in tools),
            file=sys.stderr,
            flush=True,
        )
    for tool in tools:
        tool.close()
    finished = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
    load_after = os.getloadavg()

    naff_median = statistics.median(times["naff"])
    # Within one round every tool saw about the same machine load, so the ratio of the
    # two times in the same round is less noisy than the ratio of the medians.
    per_round = {
        name: statistics.median(t / n for t, n in zip(ts, times["naff"]))
        for name, ts in times.items()
    }
    rows = []
    for tool in tools:
        median = statistics.median(times[tool.name])
        acc = accuracy(last[tool.name], truth)
        row = {
            "tool": tool.name,
            "version": tool.version,
            "settings": tool.settings,
            "median_s": median,
            "min_s": min(times[tool.name]),
            "ratio_to_naff": median / naff_median,
            "per_round_ratio_to_naff": per_round[tool.name],
            "times_s": times[tool.name],
        }
        row.update(acc)
        for key in ("stop_reason", "stop_text", "stability"):
            if key in last[tool.name]:
                row[key] = last[tool.name][key]
        rows.append(row)

    label = f" ({args.case})" if args.case else ""
    noise_text = ""
    if noise:
        noise_text = (f", {len(truth['frequencies_cycles'])} true lines in complex white noise "
                      f"at {noise['snr_db_strongest_line']:g} dB below the strongest line "
                      f"(sigma^2 = {noise['sigma2']:.3g}, seed {noise['seed']})")
    print(f"\ncase{label}: N = {truth['n_samples']}, K = {terms} complex terms asked{noise_text}; "
          f"{args.rounds} rounds, interleaved, {started} to {finished}; load average "
          f"{load_before[0]:.1f} before, {load_after[0]:.1f} after; "
          f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}; "
          f"naff built from {git_state(args.naff_bin)}")
    for tool in tools:
        if "blas" in tool.info:
            print(f"{tool.name}: numpy {tool.info.get('numpy')}, {'; '.join(tool.info['blas'])}")
    print()
    n_true = len(truth["frequencies_cycles"])
    if noise:
        print("| tool | version | median s | min s | ratio to naff | per-round ratio "
              "| terms returned | true lines within 1e-6 | max freq. error (cycles/sample) "
              "| max freq. error / CRB | rms freq. error / CRB | max amplitude error / CRB |")
        print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    else:
        print("| tool | version | median s | min s | ratio to naff | per-round ratio "
              "| terms returned | max freq. error (cycles/sample) | lines within 1e-6 "
              "| max rel. amplitude error |")
        print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for row in rows:
        head = (f"| {row['tool']} | {row['version']} | {row['median_s']:.4f} | {row['min_s']:.4f} "
                f"| {row['ratio_to_naff']:.1f} | {row['per_round_ratio_to_naff']:.1f} "
                f"| {row['terms_returned']} ")
        if noise:
            print(head + f"| {row['lines_matched']}/{n_true} "
                  f"| {row['max_frequency_error_cycles']:.2e} "
                  f"| {row['max_frequency_error_crb']:.2f} | {row['rms_frequency_error_crb']:.2f} "
                  f"| {row['max_amplitude_error_crb']:.2f} |")
        else:
            print(head + f"| {row['max_frequency_error_cycles']:.2e} "
                  f"| {row['lines_matched']}/{n_true} | {row['max_relative_amplitude_error']:.1e} |")
    print()
    for row in rows:
        stop = f"; stopped: {row['stop_reason']} ({row['stop_text']})" if row.get("stop_reason") else ""
        print(f"- {row['tool']}: {row['settings']}{stop}")
    for tool, why in skipped:
        print(f"- {tool}: not run ({why})")
    summary = {}
    fast = [r for r in rows if r["tool"] in ("nafflib", "sussix")]
    if fast:
        fastest_peer = min(fast, key=lambda r: r["median_s"])
        # The faster of the two in each round, over naff in that round.
        best = [min(ts) for ts in zip(*(times[r["tool"]] for r in fast))]
        per_round_best = statistics.median(b / n for b, n in zip(best, times["naff"]))
        summary = {
            "faster_peer": fastest_peer["tool"],
            "ratio_by_medians": fastest_peer["ratio_to_naff"],
            "per_round_ratio": fastest_peer["per_round_ratio_to_naff"],
            "per_round_ratio_to_faster_in_round": per_round_best,
        }
        verdict = "met" if fastest_peer["per_round_ratio_to_naff"] >= 20 else "NOT met"
        print(f"\nnaff (--stability off) vs the faster of nafflib 2.x and sussix "
              f"({fastest_peer['tool']}): {fastest_peer['ratio_to_naff']:.1f}x faster by medians, "
              f"{fastest_peer['per_round_ratio_to_naff']:.1f}x by per-round ratios "
              f"({per_round_best:.1f}x against the faster of the two in each round); "
              f"target >= 20x: {verdict}")
        if "naff-window" in times:
            window = statistics.median(
                b / n for b, n in zip(best, times["naff-window"]))
            summary["naff_window_per_round_ratio_to_faster_in_round"] = window
            print(f"naff --stability window vs the faster peer in each round: {window:.1f}x "
                  "(median per-round ratio)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"case": args.case, "started": started, "finished": finished,
                       "load_average": [load_before, load_after], "naff_source": git_state(args.naff_bin),
                       "truth": truth, "rows": rows, "skipped": skipped, "summary": summary},
                      fh, indent=1)


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "worker":
        worker(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mode", choices=["run"])
    parser.add_argument("signal_dir")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--terms", type=int, default=30)
    parser.add_argument("--naff-bin", default="target/release/naff")
    parser.add_argument("--bench-file", default="target/release/examples/bench_file")
    parser.add_argument("--old-python", default="")
    parser.add_argument("--json", default="")
    parser.add_argument("--skip", action="append", default=[], choices=sorted(PEERS),
                        help="leave this peer out (repeatable), e.g. the slow PyNAFF")
    parser.add_argument("--case", default="", help="name of the case, for the header")
    parser.add_argument("--naff-all-terms", action="store_true",
                        help="add a naff-snr0 row: --stability off --min-snr 0 (no significance "
                             "stop, so naff extracts as many terms as the peers)")
    drive(parser.parse_args())


if __name__ == "__main__":
    main()
