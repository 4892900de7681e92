"""Laskar's NAFF (Numerical Analysis of Fundamental Frequencies), in Rust, for numpy.

The distribution is ``naff-rs`` (``pip install naff-rs``, or ``pip install ./naff-py``
from the repository); the import name is ``naff_rs``. The PyPI name ``naff`` belongs to an
unrelated package.

Conventions (the same words as the ``naff`` command line and the Rust crate):

- Time is ``t_n = t0 + n·dt``; frequencies ν are **angular, in rad per time unit** of
  ``dt``; ``frequency_cycles`` is ν/2π (cycles per time unit; a tune when ``dt = 1`` turn).
- Complex input is decomposed as ``z(t) ≈ Σ A_k exp(+i(ν_k (t − t_origin) + φ_k))``, with
  signed ν in (−π/dt, π/dt]. For turn-by-turn data pass ``z = x − i·px`` (or ``x`` and
  ``px`` to :func:`tunes`): a particle turning clockwise in (x, px) then has a positive
  tune, as in nafflib, SUSSIX and PyNAFF.
- Real input is decomposed as ``x(t) ≈ Σ A_k cos(ν_k (t − t_origin) + φ_k)``, ν ≥ 0.
- Amplitudes ``A ≥ 0`` are those of the exponential (complex) or the cosine (real);
  phases φ in rad, in (−π, π], at ``phase_origin`` (t = 0 unless set).
- The window is Hann of order ``window_order`` (p = 1 by default; p = 0 is rectangular),
  normalised to unit mean, so a line's amplitude is read without a window factor.

:mod:`naff_rs.compat.nafflib` is a drop-in for nafflib 2.1.1 (its conventions: tunes in
cycles, Hann order 2); :mod:`naff_rs.dask` runs the analysis over a ``dask.array``.
"""

from ._naff import (
    AliasError,
    AliasReport,
    Decomposition,
    Identifier,
    InvalidOptionError,
    InvalidSeriesError,
    ModesError,
    NaffError,
    __version__,
    max_supported_terms,
)
from ._api import decompose, decompose_many, recover_aliases, tunes

__all__ = [
    "AliasError",
    "AliasReport",
    "Decomposition",
    "Identifier",
    "InvalidOptionError",
    "InvalidSeriesError",
    "ModesError",
    "NaffError",
    "__version__",
    "decompose",
    "decompose_many",
    "max_supported_terms",
    "recover_aliases",
    "tunes",
]
