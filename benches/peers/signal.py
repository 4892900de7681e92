#!/usr/bin/env python3
"""Writes the one deterministic test signal that every tool in benches/peers/ analyses.

z(n) = sum_k a_k exp(i(2 pi f_k n + phi_k)), n = 0..N-1 (dt = 1, t0 = 0), with K complex
lines at integer combinations a*f1 + b*f2 + c*f3 of three base frequencies (cycles per
sample), taken by increasing order |a|+|b|+|c| with amplitude 0.5**order; the same
construction as examples/timing.rs, plus phases drawn from a seeded generator.

Outputs (in OUT_DIR): signal.csv (columns re,im, 17 significant digits), signal.npy
(complex128, the same numbers parsed back from the CSV so every tool sees identical
samples) and truth.json (frequencies in cycles/sample, amplitudes, phases).

Usage: signal.py OUT_DIR [N] [K]
"""
import json
import sys

import numpy as np

BASE_CYCLES = (0.0312345678, 0.007654321, 0.1122334455)
SEED = 2008


def lines(terms):
    out = []
    for order in range(1, 7):
        for a in range(-order, order + 1):
            for b in range(-order, order + 1):
                c = order - abs(a) - abs(b)
                for c in (c, -c):
                    if abs(a) + abs(b) + abs(c) != order or len(out) >= terms:
                        continue
                    f = a * BASE_CYCLES[0] + b * BASE_CYCLES[1] + c * BASE_CYCLES[2]
                    if any(abs(g - f) < 1e-6 for g, _ in out):
                        continue
                    out.append((f, 0.5**order))
    if len(out) < terms:
        raise SystemExit(f"only {len(out)} distinct lines up to order 6, {terms} asked")
    return out[:terms]


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    out_dir = sys.argv[1]
    n_samples = int(sys.argv[2]) if len(sys.argv) > 2 else 65536
    terms = int(sys.argv[3]) if len(sys.argv) > 3 else 30
    rng = np.random.default_rng(SEED)
    table = lines(terms)
    phases = rng.uniform(-np.pi, np.pi, size=terms)
    n = np.arange(n_samples, dtype=np.float64)
    z = np.zeros(n_samples, dtype=np.complex128)
    for (f, a), phi in zip(table, phases):
        # The angle is reduced modulo 2 pi in double precision before the exponential.
        angle = np.mod(2.0 * np.pi * f * n + phi, 2.0 * np.pi)
        z += a * np.exp(1j * angle)
    csv_path = f"{out_dir}/signal.csv"
    with open(csv_path, "w") as fh:
        fh.write("re,im\n")
        for v in z:
            fh.write(f"{v.real:.17g},{v.imag:.17g}\n")
    parsed = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    np.save(f"{out_dir}/signal.npy", parsed[:, 0] + 1j * parsed[:, 1])
    truth = {
        "n_samples": n_samples,
        "dt": 1.0,
        "seed": SEED,
        "base_frequencies_cycles": BASE_CYCLES,
        "frequencies_cycles": [f for f, _ in table],
        "amplitudes": [a for _, a in table],
        "phases_rad": phases.tolist(),
    }
    with open(f"{out_dir}/truth.json", "w") as fh:
        json.dump(truth, fh, indent=1)
    print(f"wrote {csv_path}, signal.npy, truth.json: N={n_samples}, K={terms}")


if __name__ == "__main__":
    main()
