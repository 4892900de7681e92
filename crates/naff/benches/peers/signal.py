#!/usr/bin/env python3
"""Writes a deterministic test signal that every tool in benches/peers/ analyses.

z(n) = sum_k a_k exp(i(2 pi f_k n + phi_k)) + w(n), n = 0..N-1 (dt = 1, t0 = 0), with K
complex lines at integer combinations a*f1 + b*f2 + c*f3 of three base frequencies (cycles
per sample), taken by increasing order |a|+|b|+|c| with amplitude 0.5**order; the same
construction as examples/timing.rs, plus phases drawn from a seeded generator.

w(n) is zero unless --snr-db is given. With --snr-db S it is complex white Gaussian noise,
E|w|^2 = sigma^2 with sigma^2 = max_k a_k^2 * 10**(-S/10): S is the signal-to-noise ratio
of the STRONGEST line (power a^2 against the noise power per sample). Real and imaginary
parts are independent N(0, sigma^2/2), from numpy's default_rng(--noise-seed).

Outputs (in OUT_DIR): signal.csv (columns re,im, 17 significant digits), signal.npy
(complex128, the same numbers parsed back from the CSV so every tool sees identical
samples) and truth.json (frequencies in cycles/sample, amplitudes, phases, and with noise
sigma^2 and each line's Cramer-Rao bounds).

Cramer-Rao bounds, for one complex line of amplitude A in complex white noise of variance
sigma^2 per sample, frequency, amplitude and phase unknown (Rife & Boorstyn 1974):
  sigma_f = sqrt(6 sigma^2 / (A^2 N (N^2 - 1))) / (2 pi)   cycles/sample
  sigma_A = sqrt(sigma^2 / (2 N))

Usage: signal.py OUT_DIR [N] [K] [--snr-db S] [--noise-seed SEED]
"""
import argparse
import json
import math
import sys

import numpy as np

BASE_CYCLES = (0.0312345678, 0.007654321, 0.1122334455)
SEED = 2008
NOISE_SEED = 2026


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
    parser = argparse.ArgumentParser(usage=__doc__.split("Usage: ")[1].strip())
    parser.add_argument("out_dir")
    parser.add_argument("n_samples", nargs="?", type=int, default=65536)
    parser.add_argument("terms", nargs="?", type=int, default=30)
    parser.add_argument("--snr-db", type=float, default=None,
                        help="SNR of the strongest line against the noise, dB (no noise if absent)")
    parser.add_argument("--noise-seed", type=int, default=NOISE_SEED)
    args = parser.parse_args()
    out_dir, n_samples, terms = args.out_dir, args.n_samples, args.terms
    rng = np.random.default_rng(SEED)
    table = lines(terms)
    phases = rng.uniform(-np.pi, np.pi, size=terms)
    n = np.arange(n_samples, dtype=np.float64)
    z = np.zeros(n_samples, dtype=np.complex128)
    for (f, a), phi in zip(table, phases):
        # The angle is reduced modulo 2 pi in double precision before the exponential.
        angle = np.mod(2.0 * np.pi * f * n + phi, 2.0 * np.pi)
        z += a * np.exp(1j * angle)
    noise = None
    if args.snr_db is not None:
        peak_power = max(a for _, a in table) ** 2
        total_power = sum(a * a for _, a in table)
        sigma2 = peak_power * 10.0 ** (-args.snr_db / 10.0)
        noise_rng = np.random.default_rng(args.noise_seed)
        w = noise_rng.standard_normal((n_samples, 2)) * math.sqrt(sigma2 / 2.0)
        z += w[:, 0] + 1j * w[:, 1]
        big_n = float(n_samples)
        noise = {
            "kind": "complex white Gaussian, E|w|^2 = sigma^2, Re and Im each N(0, sigma^2/2)",
            "snr_db_strongest_line": args.snr_db,
            "snr_db_total_signal": 10.0 * math.log10(total_power / sigma2),
            "sigma2": sigma2,
            "sample_variance": float(np.mean(w[:, 0] ** 2 + w[:, 1] ** 2)),
            "seed": args.noise_seed,
            "crb_frequency_cycles": [
                math.sqrt(6.0 * sigma2 / (a * a * big_n * (big_n * big_n - 1.0))) / (2.0 * math.pi)
                for _, a in table
            ],
            "crb_amplitude": [math.sqrt(sigma2 / (2.0 * big_n)) for _ in table],
        }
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
    if noise is not None:
        truth["noise"] = noise
    with open(f"{out_dir}/truth.json", "w") as fh:
        json.dump(truth, fh, indent=1)
    extra = "" if noise is None else f", SNR {args.snr_db:g} dB (strongest line), sigma^2 = {noise['sigma2']:.3g}"
    print(f"wrote {csv_path}, signal.npy, truth.json: N={n_samples}, K={terms}{extra}")


if __name__ == "__main__":
    main()
