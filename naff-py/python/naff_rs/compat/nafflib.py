"""A drop-in for nafflib 2.1.1, computed by the naff-rs engine.

Replace ``import nafflib`` by ``from naff_rs.compat import nafflib`` (or set
``sys.modules["nafflib"] = naff_rs.compat.nafflib`` before a client such as xtrack
imports it): the function names, signatures, defaults and return types are nafflib's.

Conventions (nafflib's):

- Turn ``n = 0, 1, …, N−1``; frequencies (tunes) in **cycles per turn**.
- With ``px`` the signal analysed is ``z = x − i·px``; a complex ``x`` without ``px`` is
  ``z`` itself. Complex signals are decomposed as ``z_n ≈ Σ a_k exp(+2πi f_k n)``, with
  signed ``f_k`` in [−0.5, 0.5) and complex amplitudes ``a_k = A_k e^{iφ_k}``, the phase
  at turn 0. A line's amplitude is the windowed transform ``(1/N) Σ_n w_n z_n
  e^{−2πi f n}`` at its frequency, the window having unit mean, so a pure line
  ``A e^{i(2πfn+φ)}`` gives ``A e^{iφ}``.
- A real ``x`` without ``px`` (any array whose imaginary part is zero) is a sum of
  cosines ``x_n ≈ Σ A_k cos(2π f_k n + φ_k)``, ``f_k`` in [0, 0.5]; its complex
  amplitude is ``A_k e^{iφ_k}`` (a conjugate pair folded to positive frequency, the
  amplitude doubled), a constant (DC) line keeps its value (not doubled).
- The window is Hann of order ``window_order`` (2 by default), unit mean; ``"hann"`` is
  the only ``window_type`` (as in nafflib).

How the numbers are computed: :func:`tune`, :func:`get_tune` and
:func:`multiparticle_tunes` take the strongest windowed line alone (one FFT and a Newton
refinement of the windowed energy: nafflib's single-line estimate, converged to
round-off). :func:`harmonics`, :func:`naff`, :func:`get_tunes`, :func:`get_tunes_all`
and :func:`multiparticle_harmonics` take ``num_harmonics`` lines from
:func:`naff_rs.decompose` (every line refined and fitted jointly, not subtracted one at
a time), with its noise and amplitude floors switched off so that, like nafflib, it
returns the requested number of lines as far as the data allow. Rows of a 2-D input are
analysed in parallel in Rust (``processes`` is the number of threads; ``None``: every
core).

Differences from nafflib (also in ``docs/compat_nafflib.md``):

- **Missing lines** are NaN: frequency ``nan``, amplitude ``nan+nanj`` (nafflib's own
  value when it finds no line), with a :class:`RuntimeWarning`. This happens when more
  lines are asked for than ``N`` samples resolve at this window order
  (:func:`naff_rs.max_supported_terms`; nafflib would return round-off lines), or when
  the engine stops early (the residual is exhausted, or every remaining peak lies within
  the resolution of a line already found).
- **Non-finite samples** (a lost particle): NaN, as nafflib, but with a
  :class:`RuntimeWarning` naming the rows. A series of zeros has no line: NaN with a
  warning (nafflib returns ``−1/2^⌊log2 N⌋`` with amplitude 0).
- **Too short a series** (fewer samples than the window needs, e.g. < 16 at order 2)
  raises :class:`naff_rs.InvalidSeriesError` (nafflib returns a number).
- ``naff`` on a **real float array** analyses it as complex (``z = x + 0i``: lines at
  ±f), where nafflib's in-place subtraction raises numpy's casting error.
- ``interpolation != 0`` and ``num_harmonics < 1`` raise :class:`NafflibArgumentError`,
  a subclass of both ``AssertionError`` (what nafflib's asserts raise) and
  ``ValueError``; it is raised under ``python -O`` too.
- A ``window_type`` other than ``"hann"`` raises ``ValueError`` (nafflib: ``KeyError``).
- ``processes`` is a thread count, ``None`` meaning every core (nafflib: ``None`` is
  serial, an integer a process pool); :func:`multiparticle_tunes` always returns an
  ndarray (nafflib's pool branch returns a list).
- Values beyond round-off: the engine's Hann window is centred at ``(N−1)/2``, nafflib's
  at ``N/2 − 1`` for even ``N``, and nafflib's subtraction leaves the leakage of the
  lines not yet found in each amplitude. On one line both are exact; on several well
  separated lines both agree with the truth (and each other) to the leakage of the
  window, ~1e-10 in frequency; on lines closer than a few bins the engine's joint fit is
  the more accurate.
- Order of the lines: strongest fitted amplitude first. nafflib takes the peak of a
  coarse FFT of the first ``2^⌊log2 N⌋`` windowed samples, so lines of similar amplitude
  can come out in the other order; the two members ``±f`` of a cosine (a real ``x`` on the
  complex path: ``get_tunes``, ``get_tunes_all``, ``naff``) have equal amplitudes and
  nafflib orders them by round-off, so when ``N`` cuts a pair the member returned may
  differ (``get_tunes``' split by sign is not affected).
- Only the analysis functions (and :func:`hann`) are provided: ``henon_map``,
  ``henon_map_4D``, ``generate_signal``, ``generate_pure_KAM``, ``dfft``, ``naff_dfft``,
  ``fundamental_frequency`` and ``linear_combinations`` raise ``AttributeError``; import
  nafflib itself for them.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .. import _naff
from .._api import _threads, as_samples

__version__ = "2.1.1"
"""The nafflib API version this module reproduces (not naff-rs's version)."""

__all__ = [
    "NafflibArgumentError",
    "get_tune",
    "get_tunes",
    "get_tunes_all",
    "hann",
    "harmonics",
    "multiparticle_harmonics",
    "multiparticle_tunes",
    "naff",
    "tune",
]

# nafflib's exports that are not part of the drop-in.
_NOT_PROVIDED = (
    "henon_map",
    "henon_map_4D",
    "generate_signal",
    "generate_pure_KAM",
    "dfft",
    "naff_dfft",
    "fundamental_frequency",
    "linear_combinations",
)

# The zero-padding factor of the coarse FFT of the single-line estimate: none, as in
# nafflib (the Newton refinement starts within half a bin of the peak either way and
# converges to the same maximum).
_PADDING = 1
# Rows named in full in a warning.
_MAX_ROWS_NAMED = 20


class NafflibArgumentError(AssertionError, ValueError):
    """An argument nafflib rejects with an ``assert`` (an ``AssertionError``, and a
    ``ValueError``); raised explicitly, so also under ``python -O``."""


def __getattr__(name):
    if name in _NOT_PROVIDED:
        raise AttributeError(
            f"naff_rs.compat.nafflib does not provide {name!r}: it is not part of the drop-in "
            f"(only the frequency analysis is); import nafflib itself for it"
        )
    raise AttributeError(f"module 'naff_rs.compat.nafflib' has no attribute {name!r}")


# --------------------------------------------------------------------------------------
# Argument checks and signal assembly (nafflib's rules)
# --------------------------------------------------------------------------------------


def _check_interpolation(interpolation):
    if interpolation != 0:
        raise NafflibArgumentError(
            f"interpolation = {interpolation!r}: not supported (nafflib 2.x removed it; "
            f"only interpolation=0 is accepted)"
        )


def _check_harmonics(num_harmonics):
    if num_harmonics < 1:
        raise NafflibArgumentError(f"num_harmonics = {num_harmonics!r}: must be ≥ 1")
    return int(num_harmonics)


def _check_window(window_type):
    if not isinstance(window_type, str) or window_type.lower() != "hann":
        raise ValueError(f"window_type = {window_type!r}: only 'hann' is supported (as in nafflib)")


def _signal(x, px):
    """nafflib's signal: ``(z, real)``. With ``px``, ``z = x − i·px`` (complex); without,
    ``x`` itself, real when its imaginary part is zero everywhere."""
    if px is not None:
        return np.asarray(x) - 1j * np.asarray(px), False
    a = np.asarray(x)
    if np.any(np.imag(a) != 0):
        return a, False
    return np.real(a), True


def _rows(x, px, name="x"):
    """The 2-D signal of the multiparticle functions and which rows are real (each row
    decided on its own, as nafflib's loop over ``tune``/``harmonics`` does)."""
    a = np.asarray(x)
    if a.ndim != 2:
        raise _naff.InvalidSeriesError(
            f"{name} has shape {a.shape}: expected one series per particle (2-D)"
        )
    if px is not None:
        z = a - 1j * np.asarray(px)
        return z, np.zeros(z.shape[0], dtype=bool)
    real = ~np.any(np.imag(a) != 0, axis=1)
    return a, real


def _fold_complex(q):
    """Complex-signal frequencies from (−0.5, 0.5] to nafflib's [−0.5, 0.5)."""
    q = np.asarray(q, dtype=np.float64)
    return np.where(q >= 0.5, q - 1.0, q)


def _named(rows):
    rows = [int(r) for r in rows]
    if len(rows) <= _MAX_ROWS_NAMED:
        return str(rows)
    return f"{rows[:_MAX_ROWS_NAMED]} and {len(rows) - _MAX_ROWS_NAMED} more"


def _warn(message):
    warnings.warn(message, RuntimeWarning, stacklevel=3)


# --------------------------------------------------------------------------------------
# The two engines: the single-line estimate and the K-line decomposition
# --------------------------------------------------------------------------------------


def _fundamental_rows(z, real, window_order, n_threads):
    """Strongest line of each row: ``(frequency, complex amplitude, failed rows)``."""
    n_rows = z.shape[0]
    q = np.full(n_rows, np.nan)
    a = np.full(n_rows, np.nan + 1j * np.nan)
    order = int(window_order)
    threads = _threads(n_threads)
    for group_real in (True, False):
        idx = np.flatnonzero(real == group_real)
        if idx.size == 0:
            continue
        rows = z if idx.size == n_rows else z[idx]
        block = np.real(rows) if group_real else rows.astype(np.complex128, copy=False)
        fq, fa = _naff.fundamental(as_samples(block, 2, "x"), None, order, _PADDING, threads, True)
        q[idx] = fq if group_real else _fold_complex(fq)
        a[idx] = fa
    return q, a, np.flatnonzero(~np.isfinite(q))


def _decompose_options(terms, window_order):
    # No noise floor and no amplitude floor: nafflib returns as many lines as asked for.
    return dict(
        terms=int(terms),
        window_order=int(window_order),
        min_signal_to_noise=0.0,
        min_relative_amplitude=0.0,
    )


def _lines_rows(z, real, num_harmonics, window_order, n_threads, caller):
    """``num_harmonics`` lines of each row: amplitudes (rows, K) complex and frequencies
    (rows, K) float, in the engine's order (strongest first), missing lines NaN."""
    n_rows, n = z.shape
    k = num_harmonics
    amps = np.full((n_rows, k), np.nan + 1j * np.nan)
    freqs = np.full((n_rows, k), np.nan)
    supported = int(_naff.max_supported_terms(int(n), int(window_order)))
    terms = min(k, supported)
    finite = np.isfinite(z).all(axis=1)
    short = []
    reasons = set()
    if terms >= 1:
        options = _decompose_options(terms, window_order)
        threads = _threads(n_threads)
        for group_real in (True, False):
            idx = np.flatnonzero(finite & (real == group_real))
            if idx.size == 0:
                continue
            block = np.real(z[idx]) if group_real else z[idx].astype(np.complex128, copy=False)
            results = _naff.decompose_many(as_samples(block, 2, "x"), 1.0, 0.0, options, threads)
            for row, d in zip(idx, results):
                m = len(d)
                f = np.asarray(d.frequency_cycles, dtype=np.float64)
                freqs[row, :m] = f if group_real else _fold_complex(f)
                amps[row, :m] = d.complex_amplitude
                if m < terms:
                    short.append(row)
                    reasons.add(str(d.stop_reason))
    elif n_rows:
        raise _naff.InvalidSeriesError(
            f"{n} samples cannot hold one line with a Hann window of order {window_order}"
        )
    lost = np.flatnonzero(~finite)
    if lost.size:
        _warn(
            f"{caller}: rows {_named(lost)} have non-finite samples (lost particles?): "
            f"their lines are NaN"
        )
    if short:
        _warn(
            f"{caller}: rows {_named(short)}: the engine stopped before {terms} lines "
            f"({', '.join(sorted(reasons))}); the missing lines are NaN"
        )
    if k > supported:
        _warn(
            f"{caller}: {n} samples with a Hann window of order {window_order} resolve at "
            f"most {supported} lines; lines {supported + 1} to {k} are NaN"
        )
    return amps, freqs


def _single(z, name="x"):
    z = np.asarray(z)
    if z.ndim != 1:
        raise _naff.InvalidSeriesError(f"{name} has shape {z.shape}: expected one series (1-D)")
    return z[np.newaxis, :]


# --------------------------------------------------------------------------------------
# nafflib's API
# --------------------------------------------------------------------------------------


def hann(N, order=1):
    """nafflib's Hann window of order ``order`` at the turn indices ``N``.

    ``Nt = max(N) + 1`` and the centre is ``Nt//2 − 1`` for even ``Nt``, ``Nt//2`` for
    odd ``Nt``; the value is ``2^p·p!²/(2p)! · (1 + cos(2π(N − centre)/Nt))^p``, whose
    mean over ``Nt`` turns is 1. (The analysis functions of this module use the
    engine's window, centred at ``(Nt − 1)/2``.)
    """
    n = np.asarray(N)
    nt = np.max(n) + 1
    p = order
    centre = nt // 2 - 1 if nt % 2 == 0 else nt // 2
    norm = 2**p * math.factorial(p) ** 2 / math.factorial(2 * p)
    return norm * (1 + np.cos(2 * np.pi * (n - centre) / nt)) ** p


def tune(x, px=None, window_order=2, window_type="hann"):
    """The tune of a signal: the frequency of its strongest line, cycles per turn.

    Parameters
    ----------
    x : array_like (turns,)
        Positions (real), or the complex signal itself.
    px : array_like (turns,), optional
        Momenta: the signal is ``x − i·px`` and the tune is signed, in [−0.5, 0.5).
        Without ``px``, a real ``x`` gives the cosine's frequency in [0, 0.5].
    window_order : int, default 2
        Hann order of the window.
    window_type : {"hann"}
        The only window.

    Returns
    -------
    numpy.float64
        NaN, with a ``RuntimeWarning``, when the signal has non-finite samples or is zero.
    """
    _check_window(window_type)
    z, real = _signal(x, px)
    rows = _single(z)
    q, _, failed = _fundamental_rows(rows, np.array([real]), window_order, 1)
    if failed.size:
        why = "non-finite samples (a lost particle?)" if not np.isfinite(rows).all() else "no line (a zero series)"
        _warn(f"tune: {why}: NaN returned")
    return np.float64(q[0])


def get_tune(x, order=2, interpolation=0):
    """nafflib's backward-compatible tune: ``float(tune(x, window_order=order))``.

    A real ``x`` gives the tune in [0, 0.5] (cycles per turn); a complex ``x`` the signed
    tune in [−0.5, 0.5). ``interpolation`` must be 0 (nafflib 2.x removed the others).
    """
    _check_interpolation(interpolation)
    return float(tune(x, px=None, window_order=order, window_type="hann"))


def harmonics(x, px=None, num_harmonics=1, window_order=2, window_type="hann", to_pandas=False):
    """The ``num_harmonics`` strongest lines of a signal, strongest first.

    Parameters
    ----------
    x : array_like (turns,)
        Positions (real), or the complex signal itself.
    px : array_like (turns,), optional
        Momenta: the signal is ``z = x − i·px``, lines ``a e^{2πifn}`` with signed f in
        [−0.5, 0.5). Without ``px``, a real ``x`` is a sum of cosines ``A cos(2πfn + φ)``,
        f in [0, 0.5], whose complex amplitude is ``A e^{iφ}`` (a DC line: its value).
    num_harmonics : int, default 1
    window_order : int, default 2
        Hann order of the window.
    window_type : {"hann"}
    to_pandas : bool, default False
        Return a ``pandas.DataFrame`` with columns ``amplitude`` and ``frequency``.

    Returns
    -------
    (amplitudes, frequencies) : (ndarray complex128 (K,), ndarray float64 (K,))
        Complex amplitudes (phase at turn 0, unit-mean window) and frequencies in cycles
        per turn; lines the data cannot give are NaN (with a ``RuntimeWarning``).
    """
    _check_window(window_type)
    k = _check_harmonics(num_harmonics)
    z, real = _signal(x, px)
    amps, freqs = _lines_rows(_single(z), np.array([real]), k, window_order, 1, "harmonics")
    amplitudes, frequencies = amps[0], freqs[0]
    if to_pandas:
        import pandas as pd

        return pd.DataFrame({"amplitude": amplitudes, "frequency": frequencies})
    return amplitudes, frequencies


def naff(z, num_harmonics=1, window_order=2, window_type="hann"):
    """The ``num_harmonics`` strongest lines of the complex signal ``z``, strongest first.

    ``z_n ≈ Σ a_k e^{2πi f_k n}``: frequencies f in cycles per turn, signed, in
    [−0.5, 0.5); complex amplitudes ``a = A e^{iφ}`` with φ at turn 0 (unit-mean Hann
    window of order ``window_order``). A real array is analysed as complex (lines at ±f;
    nafflib raises a numpy casting error on it).

    Returns
    -------
    (amplitudes, frequencies) : (ndarray complex128 (K,), ndarray float64 (K,))
    """
    _check_window(window_type)
    k = _check_harmonics(num_harmonics)
    rows = _single(np.asarray(z).astype(np.complex128, copy=False), "z")
    amps, freqs = _lines_rows(rows, np.array([False]), k, window_order, 1, "naff")
    return amps[0], freqs[0]


def get_tunes(x, N=1, order=2, interpolation=0):
    """nafflib's backward-compatible line list, split by the sign of the frequency.

    The signal is ``x − i·0`` (always the complex path); for a real ``x`` ``2N`` lines are
    taken (both members of each cosine's pair ``(A/2)e^{±i(2πfn+φ)}``). Returns
    ``(Q, A, B)``: the frequencies ≥ 0 (cycles per turn), their complex amplitudes, and
    the complex amplitudes of the lines at negative frequency.
    """
    _check_interpolation(interpolation)
    if np.all(np.imag(np.asarray(x)) == 0):
        N *= 2
    amplitudes, frequencies = harmonics(x, px=0, num_harmonics=N, window_order=order)
    return (
        frequencies[frequencies >= 0],
        amplitudes[frequencies >= 0],
        amplitudes[frequencies < 0],
    )


def get_tunes_all(x, N=1, order=2, interpolation=0):
    """nafflib's backward-compatible line list ``(Q, A)``: ``N`` lines of ``x − i·0``,
    signed frequencies in cycles per turn and their complex amplitudes."""
    _check_interpolation(interpolation)
    amplitudes, frequencies = harmonics(x, px=0, num_harmonics=N, window_order=order)
    return frequencies, amplitudes


def multiparticle_tunes(x, px=None, window_order=2, window_type="hann", processes=None):
    """The tune of every particle (row), as :func:`tune` row by row, in one parallel call.

    Parameters
    ----------
    x, px : array_like (particles, turns)
        As in :func:`tune`; without ``px`` each row is real or complex on its own.
    processes : int, optional
        Threads (``None``: every core).

    Returns
    -------
    ndarray float64 (particles,)
        Cycles per turn. A lost particle (non-finite samples) or a zero row gets NaN, with
        one ``RuntimeWarning`` naming the rows.
    """
    _check_window(window_type)
    if px is not None and np.ndim(x) == 2 and not np.iscomplexobj(x):
        # x − i·px is built row by row in Rust, not as a whole complex array here.
        xs, ps = as_samples(x, 2, "x"), as_samples(px, 2, "px")
        q, _ = _naff.fundamental(xs, ps, int(window_order), _PADDING, _threads(processes), True)
        q = _fold_complex(q)
        failed = np.flatnonzero(~np.isfinite(q))

        def finite(r):
            return np.isfinite(xs[r]).all() and np.isfinite(ps[r]).all()
    else:
        z, real = _rows(x, px)
        q, _, failed = _fundamental_rows(z, real, window_order, processes)

        def finite(r):
            return np.isfinite(z[r]).all()
    if failed.size:
        # Only the failed rows are looked at again, to say why each failed.
        lost = [r for r in failed if not finite(r)]
        zero = [r for r in failed if finite(r)]
        parts = []
        if lost:
            parts.append(f"rows {_named(lost)} have non-finite samples (lost particles?)")
        if zero:
            parts.append(f"rows {_named(zero)} have no line (zero series)")
        _warn(f"multiparticle_tunes: {'; '.join(parts)}: their tunes are NaN")
    return q


def multiparticle_harmonics(
    x, px=None, num_harmonics=1, window_order=2, window_type="hann", processes=None
):
    """The ``num_harmonics`` lines of every particle (row), as :func:`harmonics` row by row.

    Returns
    -------
    (amplitudes, frequencies) : (ndarray complex128 (particles, K), ndarray float64 (particles, K))
        Missing lines, and every line of a lost particle, are NaN (``RuntimeWarning``).
    """
    _check_window(window_type)
    k = _check_harmonics(num_harmonics)
    z, real = _rows(x, px)
    return _lines_rows(z, real, k, window_order, processes, "multiparticle_harmonics")
