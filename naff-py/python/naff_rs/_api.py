"""The public functions: argument checks and dtype conversion in Python, the work in Rust."""

from __future__ import annotations

import inspect
import re
import textwrap
from typing import Literal, Optional, Sequence, Tuple, Union

import numpy as np

from . import _naff
from ._naff import Decomposition, InvalidOptionError, InvalidSeriesError

ArrayLike = Union[np.ndarray, Sequence[float], Sequence[complex]]


def as_samples(x, ndim: int, name: str = "x") -> np.ndarray:
    """``x`` as a float64 or complex128 array of ``ndim`` dimensions.

    No copy is made when ``x`` already is one (any memory layout: the extension reads a
    C-contiguous array in place and copies any other once, in row order).
    """
    a = np.asarray(x)
    if a.dtype.kind == "c":
        a = a.astype(np.complex128, copy=False)
    elif a.dtype.kind in "fiub":
        a = a.astype(np.float64, copy=False)
    else:
        raise InvalidSeriesError(f"{name} has dtype {a.dtype}: samples must be real or complex numbers")
    if a.ndim != ndim:
        want = "one series (1-D)" if ndim == 1 else "one series per row (2-D)"
        raise InvalidSeriesError(f"{name} has shape {a.shape}: expected {want}")
    return a


def engine_options(
    terms=None,
    window_order=None,
    min_signal_to_noise=None,
    min_separation=None,
    min_relative_amplitude=None,
    duplicate_tolerance=None,
    max_refinement_iterations=None,
    refinement_tolerance=None,
    phase_origin=None,
    padding=None,
    polish=None,
    stability=None,
    frequency_band=None,
) -> dict:
    """The options of the engine as the extension takes them (``None``: the default)."""
    options = dict(
        terms=terms,
        window_order=window_order,
        min_signal_to_noise=min_signal_to_noise,
        min_separation=min_separation,
        min_relative_amplitude=min_relative_amplitude,
        duplicate_tolerance=duplicate_tolerance,
        max_refinement_iterations=max_refinement_iterations,
        refinement_tolerance=refinement_tolerance,
        phase_origin=phase_origin,
        padding=padding,
        polish=polish,
        stability=stability,
        frequency_band=frequency_band,
    )
    return {k: v for k, v in options.items() if v is not None}


_OPTION_NAMES = tuple(inspect.signature(engine_options).parameters)


def _options_of(arguments: dict) -> dict:
    """The engine options among a function's arguments (its ``locals()``)."""
    return engine_options(**{name: arguments[name] for name in _OPTION_NAMES})


_OPTIONS_DOC = """
    terms : int, optional
        The most terms to extract. By default 20, or fewer when the series cannot
        support 20; more than the series supports (:func:`max_supported_terms`) is an
        error. The search also stops at the noise floor, at round-off, or when every
        remaining peak is closer to a term than the resolution (``stop_reason``).
    window_order : int, default 1
        Hann order p of the window (0 is rectangular; at most 16).
    min_signal_to_noise : float, optional
        Stop when the next term's amplitude is below this multiple of its standard error
        (by default √(2 ln(N/1e-3)): 5.3 at N = 1024). 0 switches the floor off.
    min_separation : float, optional
        The resolution rule, in bins 2π/T: no two terms closer (by default p + 1). Below
        that is super-resolution, meaningful only on exact synthetic data.
    min_relative_amplitude : float, optional
        Stop below this fraction of the strongest amplitude (default 1e-10).
    duplicate_tolerance, max_refinement_iterations, refinement_tolerance : optional
        As ``naff::NaffBuilder`` (defaults 0.1 bin, 20 passes, 1e-11 bin).
    phase_origin : float, optional
        The time phases refer to (default t = 0).
    padding : int, optional
        Zero-padding factor of the coarse FFT (default 2).
    polish : {"auto", "never", "always"}, optional
        The final least-squares polish (default "auto": when the residual is white).
    stability : {"off", "window", "halves"}, optional
        The model-error test that fills ``frequency_stability`` (default "off").
    frequency_band : (float, float), optional
        Report only terms with ν in [min, max], rad per time unit (lines outside are
        still fitted and subtracted).
"""


def decompose(
    x: ArrayLike,
    dt: float = 1.0,
    t0: float = 0.0,
    *,
    terms: Optional[int] = None,
    window_order: int = 1,
    min_signal_to_noise: Optional[float] = None,
    min_separation: Optional[float] = None,
    min_relative_amplitude: Optional[float] = None,
    duplicate_tolerance: Optional[float] = None,
    max_refinement_iterations: Optional[int] = None,
    refinement_tolerance: Optional[float] = None,
    phase_origin: Optional[float] = None,
    padding: Optional[int] = None,
    polish: Optional[Literal["auto", "never", "always"]] = None,
    stability: Optional[Literal["off", "window", "halves"]] = None,
    frequency_band: Optional[Tuple[float, float]] = None,
) -> Decomposition:
    """Decomposes one uniformly sampled series into quasi-periodic terms.

    Parameters
    ----------
    x : array_like, 1-D, real or complex
        The samples ``x(t0 + n·dt)``. Complex: ``Σ A exp(i(νt + φ))``, signed ν (for
        turn-by-turn data, ``x − i·px``); real: ``Σ A cos(νt + φ)``, ν ≥ 0.
    dt : float, default 1.0
        The time step; frequencies come out in rad per this time unit.
    t0 : float, default 0.0
        The time of the first sample.
    {options}
    Returns
    -------
    Decomposition
        The terms as numpy arrays (``frequency`` in rad per time unit,
        ``frequency_cycles``, ``amplitude``, ``phase``, ``complex_amplitude``, their
        σ's) and ``stop_reason``.

    Raises
    ------
    InvalidSeriesError
        Too short, a sample not finite, dt ≤ 0, a window longer than the data.
    InvalidOptionError
        An option out of range.
    """
    options = _options_of(locals())
    return _naff.decompose(as_samples(x, 1), float(dt), float(t0), options)


def _with_options_doc(doc: str) -> str:
    """``doc`` with its ``{options}`` line replaced by the options' documentation, at the
    line's indentation (Python ≥ 3.13 strips docstrings' common indentation when it
    compiles them; older versions keep it)."""
    match = re.search(r"^([ \t]*)\{options\}\n", doc, flags=re.M)
    if match is None:
        return doc
    options = textwrap.indent(textwrap.dedent(_OPTIONS_DOC).lstrip("\n"), match.group(1))
    return doc[: match.start()] + options + doc[match.end():]


decompose.__doc__ = _with_options_doc(decompose.__doc__)




def decompose_many(
    x: ArrayLike,
    dt: float = 1.0,
    t0: float = 0.0,
    *,
    n_threads: Optional[int] = None,
    terms: Optional[int] = None,
    window_order: int = 1,
    min_signal_to_noise: Optional[float] = None,
    min_separation: Optional[float] = None,
    min_relative_amplitude: Optional[float] = None,
    duplicate_tolerance: Optional[float] = None,
    max_refinement_iterations: Optional[int] = None,
    refinement_tolerance: Optional[float] = None,
    phase_origin: Optional[float] = None,
    padding: Optional[int] = None,
    polish: Optional[Literal["auto", "never", "always"]] = None,
    stability: Optional[Literal["off", "window", "halves"]] = None,
    frequency_band: Optional[Tuple[float, float]] = None,
) -> list:
    """Decomposes every row of a 2-D array (one series per row) with one plan.

    The rows run in parallel on ``n_threads`` threads (``None``: every core; 1: the
    calling thread only), with the GIL released. The options are those of
    :func:`decompose`. An error in any row raises, naming the row.

    Returns
    -------
    list of Decomposition
        One per row, in order.
    """
    options = _options_of(locals())
    return _naff.decompose_many(as_samples(x, 2), float(dt), float(t0), options, _threads(n_threads))


def _threads(n_threads):
    if n_threads is None:
        return None
    n = int(n_threads)
    if n < 1:
        raise InvalidOptionError(f"n_threads = {n_threads}: must be ≥ 1 (or None for every core)")
    return n


def tunes(
    x: ArrayLike,
    px: Optional[ArrayLike] = None,
    *,
    window_order: int = 1,
    method: Literal["decompose", "fundamental"] = "decompose",
    terms: Optional[int] = 1,
    n_threads: Optional[int] = None,
    on_error: Literal["raise", "nan"] = "raise",
    full_output: bool = False,
):
    """The tune of each particle: the frequency of its strongest line, in cycles per turn.

    Parameters
    ----------
    x : array_like, (turns,) or (particles, turns)
        Positions (real), or the complex ``z = x − i·px`` itself.
    px : array_like, optional
        Momenta, of the shape of ``x``: the series analysed is ``x − i·px`` (nafflib's and
        SUSSIX's sign), whose tune is signed, in (−0.5, 0.5]. Without ``px``, a real ``x``
        gives the tune in [0, 0.5].
    window_order : int, default 1
        Hann order of the window.
    method : {"decompose", "fundamental"}
        ``"decompose"``: a decomposition of ``terms`` lines, the tune being the strongest,
        with its standard error from the residual. ``"fundamental"``: the strongest
        windowed line alone (one FFT and a Newton refinement, what nafflib and SUSSIX
        compute), several times faster, with no standard error (NaN in
        ``full_output``). Both agree to round-off on an isolated line.
    terms : int or None, default 1
        Lines fitted by ``"decompose"``. With 1, the other lines of the orbit (harmonics,
        the other plane) are part of the residual, so the standard error is an upper
        bound, often by orders of magnitude (4.7e-7 against 2.4e-10 cycles for the Hénon
        orbit of ``examples/tbt.csv``), while the tune moves by less than 1e-12. ``None``
        fits as many lines as the record supports, up to 20, as ``naff tune`` on the
        command line does (the same tune and σ), at several times the cost.
    n_threads : int, optional
        Threads (``None``: every core).
    on_error : {"raise", "nan"}
        A particle whose series cannot be analysed (lost: NaN samples; no significant
        line) raises, naming its row, or gets NaN.
    full_output : bool
        Also return the standard error of each tune (cycles) and the line's amplitude.

    Returns
    -------
    ndarray (particles,) or float; with ``full_output``, ``(tune, tune_sigma, amplitude)``.
    """
    if on_error not in ("raise", "nan"):
        raise InvalidOptionError(f'on_error = {on_error!r}: must be "raise" or "nan"')
    z = np.asarray(x)
    single = z.ndim == 1
    z = as_samples(z[np.newaxis, :] if single else z, 2, "x")
    p = None
    if px is not None:
        p = np.asarray(px)
        p = as_samples(p[np.newaxis, :] if single else p, 2, "px")
        if p.dtype.kind == "c":
            raise InvalidSeriesError("px is complex: momenta must be real")
    if method == "decompose":
        if terms is not None and int(terms) < 1:
            raise InvalidOptionError(f"terms = {terms}: must be ≥ 1 (or None)")
        options = engine_options(terms=terms, window_order=window_order)
        q, sigma, amplitude = _naff.tunes(z, p, options, _threads(n_threads), on_error == "nan")
    elif method == "fundamental":
        q, a = _naff.fundamental(z, p, int(window_order), 2, _threads(n_threads), on_error == "nan")
        sigma, amplitude = np.full(q.shape, np.nan), np.abs(a)
    else:
        raise InvalidOptionError(f'method = {method!r}: must be "decompose" or "fundamental"')
    if single:
        q, sigma, amplitude = float(q[0]), float(sigma[0]), float(amplitude[0])
    return (q, sigma, amplitude) if full_output else q


def recover_aliases(
    first: Decomposition,
    second: Decomposition,
    *,
    n_sigma: Optional[float] = None,
    amplitude_tolerance: Optional[float] = None,
    phase_tolerance: Optional[float] = None,
    integer_tolerance: Optional[float] = None,
    phase_origin: Optional[float] = None,
    max_branch: Optional[int] = None,
):
    """Recovers frequencies above the Nyquist limit from two samplings of one signal.

    ``first`` and ``second`` decompose the same signal sampled with close steps
    ``h1 = first.dt`` and ``h2 = second.dt`` (Laskar 2004; Noyelles, Lemaître & Vienne
    2008, Sect. 4.2, eqs. 56–62). Lines are paired by amplitude and phase; each pair's
    integers ``k1``, ``k2`` and true frequency are solved for and tested.

    Returns
    -------
    AliasReport
    """
    return _naff.recover_aliases(
        first, second, n_sigma, amplitude_tolerance, phase_tolerance, integer_tolerance,
        phase_origin, max_branch,
    )


__all__ = ["decompose", "decompose_many", "recover_aliases", "tunes", "as_samples", "engine_options"]
