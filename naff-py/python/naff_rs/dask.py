"""The analysis over a ``dask.array``: tunes, fundamentals and decompositions of many particles.

Every function here takes ``x`` of shape ``(particles, turns)`` (a ``dask.array.Array``, or
a numpy array, which is wrapped) and returns a *lazy* dask array with one value per
particle. Each particle's series is analysed alone, so the numbers are **identical**
(bit for bit, not merely close) to the in-process call on the computed arrays
(:func:`naff_rs.tunes`, :func:`naff_rs.decompose_many`, ``naff_rs._naff.fundamental``),
whatever the chunking and whichever scheduler runs the graph.

Chunking
--------
Particles are independent; turns are not: one particle's whole series is needed at once.

- Chunk the **particles** in blocks of a few hundred to a few thousand rows: a block is
  one task, and a task should last long enough (≳ 10 ms) for the scheduler's overhead
  (≈ 1 ms a task, more on a distributed cluster) not to matter, with enough blocks to keep
  every worker thread busy.
- Keep the **turns in one chunk**. When they are split, the functions rechunk them with
  ``x.rechunk({1: -1})`` (a shuffle of the data between workers); it is cheaper to read
  or generate the data that way in the first place.
- ``px`` is brought to the chunks of ``x`` (same particle blocks, turns in one chunk).
- A numpy input is wrapped with ``da.from_array(x, chunks=(1000, -1))``
  (:data:`NUMPY_PARTICLE_CHUNK` rows a block).

Threads: ``n_workers × threads_per_worker = cores; each task one thread``
-------------------------------------------------------------------------
The engine parallelises over rows with rayon, which by default uses every core. Dask's
nanny limits OpenMP/MKL/OpenBLAS threads in its workers (``OMP_NUM_THREADS`` …) but not
rayon's, so a worker running ``threads_per_worker`` tasks at once, each on every core,
would oversubscribe the machine. The rule here: Dask already runs as many tasks at once
as it was given threads, so each task runs on **one** thread, and the worker uses exactly
the threads it was given. Size the cluster so that ``n_workers × threads_per_worker``
equals the cores of the machine (or the allocation). :func:`task_threads` implements the
rule; every function's ``n_threads`` overrides it (e.g. ``threads_per_worker=1`` with
``n_threads=8`` on an 8-core worker: one task at a time, each on 8 threads).

LocalCluster (one machine, several processes)
---------------------------------------------
::

    import dask.array as da
    from dask.distributed import Client, LocalCluster
    import naff_rs.dask

    with LocalCluster(n_workers=4, threads_per_worker=2) as cluster, Client(cluster):
        x = da.from_zarr("tracking.zarr", component="x")      # (particles, turns)
        px = da.from_zarr("tracking.zarr", component="px")
        q = naff_rs.dask.tunes(x, px).compute()                 # ndarray (particles,)

Without a ``Client``, ``.compute()`` runs on Dask's local threaded scheduler (one thread
per core, one engine thread per task).

A real cluster
--------------
Start a scheduler (``dask scheduler``) and, on each node, workers sized to its cores
(``dask worker tcp://scheduler:8786 --nworkers 8 --nthreads 4`` on a 32-core node), or use
``dask-jobqueue`` (``SLURMCluster(cores=32, processes=8)``, …); then
``Client("tcp://scheduler:8786")`` and the same calls. ``naff_rs`` must be installed
on every worker. Results come back by pickle: floats, and :class:`naff_rs.Decomposition`
objects (which pickle) for :func:`decompose`.

Ray, or any other engine that ships Python objects between processes, works the same way
(``ray.remote(naff_rs.decompose_many)``, with ``n_threads`` set to the task's CPUs): every
result class and exception of ``naff_rs`` pickles by its module path. Ray is not among the
test dependencies.

Errors
------
A particle that cannot be analysed raises when the graph is computed, with the error of
the in-process call (:class:`naff_rs.InvalidSeriesError` …) naming its row in the whole
array (not in its block): ``"row 1234: sample 17 is not finite (NaN)"``.
:func:`tunes` (``on_error="nan"``) and :func:`fundamental` (``nan_on_error=True``) can
give NaN instead.
"""

from __future__ import annotations

import inspect
import multiprocessing
import re
import sys
import threading
from contextlib import contextmanager
from typing import Literal, Optional

import numpy as np

import dask.array as da

from . import _naff
from ._api import _threads, as_samples, engine_options
from ._api import decompose_many as _decompose_many
from ._api import tunes as _tunes
from ._naff import InvalidOptionError, InvalidSeriesError, NaffError, max_supported_terms

#: Rows per block when a numpy array is wrapped into a dask array.
NUMPY_PARTICLE_CHUNK = 1000

_ENGINE_OPTIONS = frozenset(inspect.signature(engine_options).parameters)


# --------------------------------------------------------------------------- threads


def _in_distributed_worker() -> bool:
    if "distributed" not in sys.modules:  # not imported: no worker in this process
        return False
    try:
        from distributed import get_worker

        get_worker()
        return True
    except (ImportError, ValueError):
        return False


def task_threads(n_threads: Optional[int] = None) -> Optional[int]:
    """The engine threads a task runs on: ``n_threads`` if given, else Dask's share.

    Meant to be called from inside a task. With ``n_threads = None``:

    - 1 inside a Dask distributed worker (``distributed.get_worker()`` succeeds): the
      worker runs ``threads_per_worker`` tasks at once, so it uses exactly the threads it
      was given;
    - 1 off the main thread, which is where Dask's local threaded scheduler runs its
      tasks (one per core at once), and in a child process, where the multiprocessing
      scheduler runs them (one process per core);
    - ``None`` (every core, rayon's pool) otherwise, i.e. under the synchronous scheduler,
      which runs one task at a time in the calling thread.

    Parameters
    ----------
    n_threads : int, optional
        An explicit thread count (≥ 1), returned as it is.

    Returns
    -------
    int or None
        The ``n_threads`` to hand to the engine (``None``: every core).
    """
    if n_threads is not None:
        return _threads(n_threads)
    if _in_distributed_worker():
        return 1
    if threading.current_thread() is not threading.main_thread():
        return 1
    if multiprocessing.parent_process() is not None:
        return 1
    return None


# --------------------------------------------------------------------------- inputs


def _as_dask(x, name: str) -> da.Array:
    """``x`` as a 2-D numeric dask array with the turns in one chunk."""
    if not isinstance(x, da.Array):
        a = np.asarray(x)
        x = da.from_array(a, chunks=(NUMPY_PARTICLE_CHUNK, -1) if a.ndim == 2 else "auto")
    if x.ndim != 2:
        raise InvalidSeriesError(f"{name} has shape {x.shape}: expected (particles, turns)")
    if x.dtype.kind not in "fiubc":
        raise InvalidSeriesError(f"{name} has dtype {x.dtype}: samples must be real or complex numbers")
    if x.numblocks[1] != 1:
        x = x.rechunk({1: -1})
    return x


def _with_px(x, px):
    """``x`` and ``px`` as dask arrays with the same chunks (the blocks of ``x``)."""
    x = _as_dask(x, "x")
    if px is None:
        return x, None
    px = _as_dask(px, "px")
    if px.shape != x.shape:
        raise InvalidSeriesError(f"px has shape {px.shape}, x has shape {x.shape}: they must be equal")
    if px.dtype.kind == "c":
        raise InvalidSeriesError("px is complex: momenta must be real")
    if x.dtype.kind == "c":
        raise InvalidSeriesError("x is complex and px is given: pass either z = x − i·px alone, or real x and px")
    if px.chunks != x.chunks:
        px = px.rechunk(x.chunks)
    return x, px


def _samples(block, name: str) -> np.ndarray:
    """A block as the engine takes it: float64 or complex128.

    Blocks deserialised on a distributed worker can sit at an address that is not a
    multiple of 8 (numpy flags them not ALIGNED); the extension copies those once.
    """
    return as_samples(block, 2, name)


def _row_offset(block_info) -> int:
    if not block_info:
        return 0
    return int(block_info[0]["array-location"][0][0])


@contextmanager
def _global_rows(offset: int):
    """Re-raises the engine's ``"row i: …"`` errors with the row in the whole array."""
    try:
        yield
    except NaffError as e:
        m = re.match(r"row (\d+): (.*)", str(e), re.S)
        if m is None or offset == 0:
            raise
        raise type(e)(f"row {offset + int(m.group(1))}: {m.group(2)}") from None


def _engine_kwargs(options: dict) -> dict:
    unknown = sorted(set(options) - _ENGINE_OPTIONS)
    if unknown:
        raise InvalidOptionError(
            f"unknown option {unknown[0]!r}: the options are those of naff_rs.decompose "
            f"({', '.join(sorted(_ENGINE_OPTIONS))})"
        )
    options = dict(options)
    options.setdefault("window_order", 1)
    return options


def _map_rows(block, x, px, *, dtype, meta, chunks=None, token, **kwargs):
    """``block`` over the particle blocks of ``x`` (and ``px``), the turns axis dropped or
    replaced by ``chunks[1]``; ``dtype`` and ``meta`` given, so never called on dummy data."""
    arrays = (x,) if px is None else (x, px)
    if chunks is None:
        return da.map_blocks(block, *arrays, dtype=dtype, meta=meta, drop_axis=1, token=token, **kwargs)
    return da.map_blocks(block, *arrays, dtype=dtype, meta=meta, chunks=chunks, token=token, **kwargs)


# --------------------------------------------------------------------------- tunes


def _tunes_block(x, px=None, *, window_order, terms, on_error, n_threads, block_info=None):
    if x.shape[0] == 0:
        return np.empty((0,), dtype=float)
    x = _samples(x, "x")
    px = None if px is None else _samples(px, "px")
    with _global_rows(_row_offset(block_info)):
        return _tunes(x, px, window_order=window_order, terms=terms, on_error=on_error,
                      n_threads=task_threads(n_threads))


def tunes(
    x,
    px=None,
    *,
    window_order: int = 1,
    terms: Optional[int] = 1,
    on_error: Literal["raise", "nan"] = "raise",
    n_threads: Optional[int] = None,
) -> da.Array:
    """The tune of each particle, lazily: :func:`naff_rs.tunes` over a dask array.

    Parameters
    ----------
    x : dask.array.Array or array_like, (particles, turns)
        Positions (real), or the complex ``z = x − i·px``. Turns split over several chunks
        are rechunked to one (``x.rechunk({1: -1})``).
    px : dask.array.Array or array_like, optional
        Momenta, of the shape of ``x`` (brought to its chunks): the series analysed is
        ``x − i·px``, whose tune is signed, in (−0.5, 0.5]. Without ``px``, a real ``x``
        gives the tune in [0, 0.5].
    window_order : int, default 1
        Hann order of the window.
    terms : int or None, default 1
        Lines fitted before the tune is read, as in :func:`naff_rs.tunes`.
    on_error : {"raise", "nan"}
        A particle whose series cannot be analysed raises at compute time, naming its row
        in the whole array, or gets NaN.
    n_threads : int, optional
        Engine threads per task (``None``: :func:`task_threads`, 1 in a Dask worker).

    Returns
    -------
    dask.array.Array, float64, (particles,)
        The tune (cycles per turn) of the strongest line of each particle, equal to
        ``naff_rs.tunes`` on the computed arrays.
    """
    if on_error not in ("raise", "nan"):
        raise InvalidOptionError(f'on_error = {on_error!r}: must be "raise" or "nan"')
    _threads(n_threads)
    x, px = _with_px(x, px)
    return _map_rows(
        _tunes_block, x, px, dtype=np.float64, meta=np.empty((0,), dtype=np.float64),
        token="naff-rs-tunes", window_order=window_order, terms=terms, on_error=on_error,
        n_threads=n_threads,
    )


# --------------------------------------------------------------------------- fundamental


def _fundamental_block(x, px=None, *, window_order, padding, n_threads, nan_on_error, amplitude,
                       block_info=None):
    n = x.shape[0]
    if n == 0:
        return np.empty((0, 2) if amplitude else (0,), dtype=complex if amplitude else float)
    z = _samples(x, "x")
    p = None if px is None else _samples(px, "px")
    with _global_rows(_row_offset(block_info)):
        f, a = _naff.fundamental(z, p, int(window_order), int(padding), task_threads(n_threads),
                                 bool(nan_on_error))
    if not amplitude:
        return f
    out = np.empty((n, 2), dtype=np.complex128)
    out[:, 0] = f
    out[:, 1] = a
    return out


def fundamental(
    x,
    px=None,
    *,
    window_order: int = 1,
    padding: int = 2,
    n_threads: Optional[int] = None,
    nan_on_error: bool = False,
    return_amplitude: bool = False,
):
    """The strongest line of each particle alone, lazily (nafflib's single-line estimate).

    One windowed FFT and a Newton search on the windowed energy per particle, no other
    line fitted: faster than :func:`tunes` and what nafflib reports as a tune, but biased
    by the other lines' leakage where :func:`tunes` is not.

    Parameters
    ----------
    x, px : dask.array.Array or array_like, (particles, turns)
        As in :func:`tunes`: the series is ``x`` or ``x − i·px``.
    window_order : int, default 1
        Hann order of the window (nafflib's default is 2).
    padding : int, default 2
        Zero-padding factor of the coarse FFT.
    n_threads : int, optional
        Engine threads per task (``None``: :func:`task_threads`).
    nan_on_error : bool, default False
        A row that has no line (zeros) or is not finite gets NaN instead of raising.
    return_amplitude : bool, default False
        Also return the complex amplitude.

    Returns
    -------
    dask.array.Array, float64, (particles,)
        The frequency in cycles per turn (sample): in (−0.5, 0.5] for complex series
        (and with ``px``), in [0, 0.5] for real ones.
    (frequency, amplitude) with ``return_amplitude``
        ``amplitude`` complex128, ``A·e^{iφ}`` with φ at the first turn, normalised so a
        pure line ``A·e^{2πi f n}`` gives ``A`` (for a real series, the cosine's).
        Computed by one task per block: ``dask.compute(frequency, amplitude)`` runs the
        engine once.
    """
    _threads(n_threads)
    x, px = _with_px(x, px)
    kwargs = dict(window_order=window_order, padding=padding, n_threads=n_threads,
                  nan_on_error=bool(nan_on_error), amplitude=bool(return_amplitude))
    if not return_amplitude:
        return _map_rows(_fundamental_block, x, px, dtype=np.float64,
                         meta=np.empty((0,), dtype=np.float64), token="naff-rs-fundamental", **kwargs)
    packed = _map_rows(_fundamental_block, x, px, dtype=np.complex128,
                       meta=np.empty((0, 0), dtype=np.complex128), chunks=(x.chunks[0], (2,)),
                       token="naff-rs-fundamental", **kwargs)
    return packed[:, 0].real, packed[:, 1]


# --------------------------------------------------------------------------- decompose


def _decompose_block(x, *, dt, t0, n_threads, options, block_info=None):
    out = np.empty((x.shape[0],), dtype=object)
    if x.shape[0] == 0:
        return out
    with _global_rows(_row_offset(block_info)):
        decs = _decompose_many(_samples(x, "x"), dt, t0, n_threads=task_threads(n_threads), **options)
    for i, d in enumerate(decs):
        out[i] = d
    return out


def decompose(x, dt: float = 1.0, t0: float = 0.0, *, n_threads: Optional[int] = None, **options) -> da.Array:
    """The decomposition of each particle, lazily: :func:`naff_rs.decompose_many` over a dask array.

    Parameters
    ----------
    x : dask.array.Array or array_like, (particles, turns), real or complex
        One series per row (for turn-by-turn data, ``x − i·px``). Turns are rechunked to
        one chunk when split.
    dt, t0 : float
        The time step and the time of the first sample (frequencies in rad per unit of dt).
    n_threads : int, optional
        Engine threads per task (``None``: :func:`task_threads`).
    **options
        The engine options of :func:`naff_rs.decompose` (``terms``, ``window_order`` = 1,
        ``min_signal_to_noise``, …); an unknown name is an error.

    Returns
    -------
    dask.array.Array, object, (particles,)
        One :class:`naff_rs.Decomposition` per particle, equal (``==``) to the in-process
        one. They pickle, so they come back from worker processes.
    """
    _threads(n_threads)
    options = _engine_kwargs(options)
    x = _as_dask(x, "x")
    return _map_rows(_decompose_block, x, None, dtype=object, meta=np.empty((0,), dtype=object),
                     token="naff-rs-decompose", dt=float(dt), t0=float(t0), n_threads=n_threads,
                     options=options)


def _harmonics_block(x, *, terms, dt, t0, cycles, n_threads, options, block_info=None):
    n = x.shape[0]
    out = np.full((n, 2 * terms), np.nan + 1j * np.nan, dtype=np.complex128)
    if n == 0:
        return out
    with _global_rows(_row_offset(block_info)):
        decs = _decompose_many(_samples(x, "x"), dt, t0, n_threads=task_threads(n_threads), terms=terms, **options)
    for i, d in enumerate(decs):
        m = len(d)
        out[i, :m] = d.frequency_cycles if cycles else d.frequency
        out[i, terms:terms + m] = d.complex_amplitude
    return out


def harmonics(
    x,
    terms: int,
    dt: float = 1.0,
    t0: float = 0.0,
    *,
    cycles: bool = False,
    n_threads: Optional[int] = None,
    **options,
):
    """The first ``terms`` lines of each particle as fixed-size numeric dask arrays.

    Each row is :func:`naff_rs.decompose` with ``terms`` (and ``options``); its lines, in
    the engine's order (the order of extraction), fill the first columns, and the columns
    past the number of lines the engine found (it stops at the noise floor, at round-off
    or at the resolution limit, see ``stop_reason``) are **NaN** (``nan + nan·j`` for the
    amplitude). Count a row's lines with ``np.isfinite(frequency).sum(axis=1)``.

    Parameters
    ----------
    x : dask.array.Array or array_like, (particles, turns), real or complex
        As in :func:`decompose`.
    terms : int
        K, the columns of the result: the most lines per particle (at most
        ``naff_rs.max_supported_terms(turns, window_order)``).
    dt, t0 : float
        The time step and the time of the first sample.
    cycles : bool, default False
        Frequencies in cycles per time unit (``frequency_cycles``) instead of rad per time
        unit (``frequency``).
    n_threads : int, optional
        Engine threads per task (``None``: :func:`task_threads`).
    **options
        The other engine options of :func:`naff_rs.decompose`.

    Returns
    -------
    frequency : dask.array.Array, float64, (particles, terms)
        ν (rad per time unit, signed for complex series) or ν/2π with ``cycles``.
    amplitude : dask.array.Array, complex128, (particles, terms)
        The complex amplitude ``A·e^{iφ}`` (``np.abs``: A; ``np.angle``: φ at
        ``phase_origin``, t = 0 by default), the ``complex_amplitude`` of the
        Decomposition. Both come from one task per block: ``dask.compute(frequency,
        amplitude)`` runs the engine once.
    """
    if isinstance(terms, bool) or not isinstance(terms, (int, np.integer)) or terms < 1:
        raise InvalidOptionError(f"terms = {terms!r}: must be an integer ≥ 1")
    terms = int(terms)
    if "terms" in options:
        raise InvalidOptionError("terms is given twice")
    _threads(n_threads)
    options = _engine_kwargs(options)
    x = _as_dask(x, "x")
    n_turns = x.shape[1]
    if not np.isnan(n_turns):
        limit = max_supported_terms(int(n_turns), int(options["window_order"]))
        if terms > limit:
            raise InvalidOptionError(
                f"terms = {terms}: {n_turns} samples with window order {options['window_order']} "
                f"support at most {limit}"
            )
    packed = _map_rows(
        _harmonics_block, x, None, dtype=np.complex128, meta=np.empty((0, 0), dtype=np.complex128),
        chunks=(x.chunks[0], (2 * terms,)), token="naff-rs-harmonics", terms=terms, dt=float(dt),
        t0=float(t0), cycles=bool(cycles), n_threads=n_threads, options=options,
    )
    return packed[:, :terms].real, packed[:, terms:]


__all__ = ["NUMPY_PARTICLE_CHUNK", "decompose", "fundamental", "harmonics", "task_threads", "tunes"]
