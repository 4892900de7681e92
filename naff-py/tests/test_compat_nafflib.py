"""naff_rs.compat.nafflib against nafflib 2.1.1 (the oracle) and against analytic truth.

Tolerances:
- nafflib vs truth, on the clean signals below (lines ≥ 0.09 cycles apart, Hann order
  ≥ 2): frequencies ≤ 1e-10, amplitudes ≤ 1e-8. Its one-at-a-time subtraction leaves the
  window leakage of the other lines (~(N Δf)^-(2p+1)), which is why order 1 is not used
  for the multi-line comparisons (there nafflib is off by up to 1e-6 in amplitude).
- compat vs truth: the engine fits the lines jointly, so it is exact to round-off:
  frequencies ≤ 1e-13 cycles, amplitudes ≤ 1e-11 (a few thousand samples summed in
  double precision, relative error ~1e-13).
- compat vs nafflib: the tolerance of nafflib vs truth (1e-10, 1e-8).
"""

import sys
import warnings

import numpy as np
import pytest

import naff_rs
from naff_rs.compat import nafflib as compat

nafflib = pytest.importorskip("nafflib")

F_NAFFLIB, A_NAFFLIB = 1e-10, 1e-8
F_EXACT, A_EXACT = 1e-13, 1e-11

# Well separated lines (also from their mirror images −f, for the real signals), with
# amplitudes a factor ~2 apart so that "strongest first" is unambiguous.
COMPLEX_FREQS = [0.31, -0.21, 0.05, -0.4, 0.17]
REAL_FREQS = [0.31, 0.12, 0.21, 0.41, 0.06]
AMPS = [1.0, 0.5, 0.25, 0.12, 0.06]
PHASES = [0.3, -1.1, 2.0, 0.7, -2.5]


def signal(n, k, real):
    """``k`` lines of the table on ``n`` turns: (series, true frequencies, true complex amplitudes)."""
    t = np.arange(n)
    f = np.array((REAL_FREQS if real else COMPLEX_FREQS)[:k])
    a = np.array(AMPS[:k]) * np.exp(1j * np.array(PHASES[:k]))
    if real:
        x = sum(abs(ak) * np.cos(2 * np.pi * fk * t + np.angle(ak)) for fk, ak in zip(f, a))
    else:
        x = sum(ak * np.exp(2j * np.pi * fk * t) for fk, ak in zip(f, a))
    return x, f, a


def assert_same_kind(ours, theirs):
    assert type(ours) is type(theirs)
    if isinstance(theirs, np.ndarray):
        assert ours.dtype == theirs.dtype
        assert ours.shape == theirs.shape


def check_lines(ours, theirs, f_true, a_true):
    """(amplitudes, frequencies) of compat and nafflib against each other and the truth."""
    (a1, f1), (a0, f0) = ours, theirs
    for x1, x0 in zip(ours, theirs):
        assert_same_kind(x1, x0)
    # nafflib is that precise on this signal: the comparison below means something.
    assert np.max(np.abs(f0 - f_true)) <= F_NAFFLIB
    assert np.max(np.abs(a0 - a_true)) <= A_NAFFLIB
    assert np.max(np.abs(f1 - f_true)) <= F_EXACT
    assert np.max(np.abs(a1 - a_true)) <= A_EXACT
    assert np.max(np.abs(f1 - f0)) <= F_NAFFLIB
    assert np.max(np.abs(a1 - a0)) <= A_NAFFLIB


# --------------------------------------------------------------------------------------
# Clean signals: every analysis function
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1000, 1024, 2048, 3000])
@pytest.mark.parametrize("real", [False, True], ids=["complex", "real"])
@pytest.mark.parametrize("k", [1, 3, 5])
def test_harmonics_clean_default_order(n, real, k):
    x, f, a = signal(n, k, real)
    check_lines(compat.harmonics(x, num_harmonics=k), nafflib.harmonics(x, num_harmonics=k), f, a)


@pytest.mark.parametrize("n", [1000, 2048])
@pytest.mark.parametrize("real", [False, True], ids=["complex", "real"])
@pytest.mark.parametrize("order", [3, 4])
def test_harmonics_clean_other_orders(n, real, order):
    x, f, a = signal(n, 4, real)
    ours = compat.harmonics(x, num_harmonics=4, window_order=order)
    check_lines(ours, nafflib.harmonics(x, num_harmonics=4, window_order=order), f, a)


def test_harmonics_with_px_is_x_minus_i_px():
    z, f, a = signal(1500, 3, real=False)
    x, px = z.real, -z.imag  # z = x − i·px
    check_lines(
        compat.harmonics(x, px, num_harmonics=3), nafflib.harmonics(x, px, num_harmonics=3), f, a
    )


def test_harmonics_dc_line_not_doubled():
    n = 1024
    t = np.arange(n)
    x = 0.3 + 1.5 * np.cos(2 * np.pi * 0.2 * t + 0.4)
    a1, f1 = compat.harmonics(x, num_harmonics=2)
    a0, f0 = nafflib.harmonics(x, num_harmonics=2)
    truth_f, truth_a = np.array([0.2, 0.0]), np.array([1.5 * np.exp(0.4j), 0.3])
    check_lines((a1, f1), (a0, f0), truth_f, truth_a)


def test_harmonics_to_pandas():
    x, f, a = signal(1024, 3, real=True)
    ours = compat.harmonics(x, num_harmonics=3, to_pandas=True)
    theirs = nafflib.harmonics(x, num_harmonics=3, to_pandas=True)
    assert list(ours.columns) == list(theirs.columns) == ["amplitude", "frequency"]
    assert list(ours.dtypes) == list(theirs.dtypes)
    assert ours.shape == theirs.shape == (3, 2)
    check_lines(
        (ours["amplitude"].to_numpy(), ours["frequency"].to_numpy()),
        (theirs["amplitude"].to_numpy(), theirs["frequency"].to_numpy()),
        f,
        a,
    )


@pytest.mark.parametrize("n", [1000, 2048])
@pytest.mark.parametrize("order", [2, 3])
def test_naff_clean(n, order):
    z, f, a = signal(n, 5, real=False)
    ours = compat.naff(z, num_harmonics=5, window_order=order)
    check_lines(ours, nafflib.naff(z, num_harmonics=5, window_order=order), f, a)
    if order == 2:
        check_lines(compat.naff(z, 5), nafflib.naff(z, 5), f, a)


@pytest.mark.parametrize("n", [1000, 1024, 3000])
@pytest.mark.parametrize("order", [1, 2, 3])
def test_tune_and_get_tune_clean(n, order):
    # One line (plus a weaker one): the single-line estimate of both is exact to round-off
    # on one line; the weaker line 0.26 cycles away biases it by < 1e-10 at order ≥ 1.
    t = np.arange(n)
    z = 0.8 * np.exp(1j * (2 * np.pi * -0.137 * t + 0.9))
    x, px = z.real, -z.imag
    xr = 1.2 * np.cos(2 * np.pi * 0.137 * t - 1.3)
    cases = [
        (compat.tune(x, px, window_order=order), nafflib.tune(x, px, window_order=order), -0.137),
        (compat.tune(z, window_order=order), nafflib.tune(z, window_order=order), -0.137),
        (compat.tune(xr, window_order=order), nafflib.tune(xr, window_order=order), 0.137),
        (compat.get_tune(xr, order=order), nafflib.get_tune(xr, order=order), 0.137),
        (compat.get_tune(z, order), nafflib.get_tune(z, order), -0.137),
    ]
    for ours, theirs, truth in cases:
        assert_same_kind(ours, theirs)
        assert abs(theirs - truth) <= F_NAFFLIB
        assert abs(ours - truth) <= F_EXACT
        assert abs(ours - theirs) <= F_NAFFLIB
    if order == 2:
        assert compat.tune(x, px) == compat.tune(x, px, window_order=2)
        assert compat.get_tune(xr) == compat.get_tune(xr, 2)


def test_tune_near_half_is_negative():
    # A complex line at −0.5 + 1e-4 — and the FFT bin at +0.5 — come out in [−0.5, 0.5).
    t = np.arange(1024)
    z = np.exp(2j * np.pi * (-0.5 + 1e-4) * t)
    q0, q1 = nafflib.tune(z), compat.tune(z)
    assert abs(q0 - (-0.5 + 1e-4)) <= F_NAFFLIB
    assert abs(q1 - q0) <= F_NAFFLIB
    # Exactly −0.5 (alternating signs): ours is −0.5, not +0.5.
    assert compat.tune(np.exp(1j * np.pi * t) * (1 + 0.5j)) == -0.5


@pytest.mark.parametrize("real", [False, True], ids=["complex", "real"])
@pytest.mark.parametrize("order", [2, 3])
def test_get_tunes_and_get_tunes_all(real, order):
    n = 2048
    x, f, a = signal(n, 3, real)
    q1, a1, b1 = compat.get_tunes(x, 3, order)
    q0, a0, b0 = nafflib.get_tunes(x, 3, order)
    for ours, theirs in zip((q1, a1, b1), (q0, a0, b0)):
        assert_same_kind(ours, theirs)
    if real:
        # x − i·0: each cosine is the pair (A/2)e^{±i(2πfn+φ)}, 2N lines; Q ≥ 0.
        truth_q, truth_a, truth_b = f, a / 2, np.conj(a) / 2
    else:
        pos = f >= 0
        truth_q, truth_a, truth_b = f[pos], a[pos], a[~pos]
    for ours, theirs, truth, tol in (
        (q1, q0, truth_q, F_NAFFLIB),
        (a1, a0, truth_a, A_NAFFLIB),
        (b1, b0, truth_b, A_NAFFLIB),
    ):
        assert ours.shape == truth.shape
        assert np.max(np.abs(theirs - truth)) <= tol
        assert np.max(np.abs(ours - truth)) <= (F_EXACT if tol == F_NAFFLIB else A_EXACT)
        assert np.max(np.abs(ours - theirs)) <= tol

    # get_tunes_all: N lines of x − i·0, signed. On a real x the two members of a pair
    # have equal amplitudes and nafflib's order between them is decided by round-off
    # (documented), so whole pairs are asked for and compared sorted by frequency.
    k = 6 if real else 3
    qa1, aa1 = compat.get_tunes_all(x, k, order)
    qa0, aa0 = nafflib.get_tunes_all(x, k, order)
    assert_same_kind(qa1, qa0)
    assert_same_kind(aa1, aa0)
    assert qa1.shape == (k,)
    if real:
        i1, i0 = np.argsort(qa1), np.argsort(qa0)
        qa1, aa1, qa0, aa0 = qa1[i1], aa1[i1], qa0[i0], aa0[i0]
    assert np.max(np.abs(qa1 - qa0)) <= F_NAFFLIB
    assert np.max(np.abs(aa1 - aa0)) <= A_NAFFLIB


def test_multiparticle_harmonics_clean():
    rows = [signal(n, 3, real) for n, real in [(1024, False)] * 2]
    # Different phases per row: rotate each row's signal.
    z = np.array([rows[0][0], rows[1][0] * np.exp(0.7j)])
    f = rows[0][1]
    a = np.array([rows[0][2], rows[1][2] * np.exp(0.7j)])
    x, px = z.real, -z.imag
    ours = compat.multiparticle_harmonics(x, px, num_harmonics=3)
    theirs = nafflib.multiparticle_harmonics(x, px, num_harmonics=3)
    for o, t in zip(ours, theirs):
        assert_same_kind(o, t)
        assert o.shape == (2, 3)
    for r in range(2):
        check_lines((ours[0][r], ours[1][r]), (theirs[0][r], theirs[1][r]), f, a[r])
    # Real rows, no px.
    xr, fr, ar = signal(1024, 2, real=True)
    ours = compat.multiparticle_harmonics(np.array([xr, xr]), num_harmonics=2, window_order=3)
    theirs = nafflib.multiparticle_harmonics(np.array([xr, xr]), num_harmonics=2, window_order=3)
    for r in range(2):
        check_lines((ours[0][r], ours[1][r]), (theirs[0][r], theirs[1][r]), fr, ar)


# --------------------------------------------------------------------------------------
# 4D Hénon orbits
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def henon():
    """Coupled 4D Hénon orbits (Qx = 0.28, Qy = 0.31), bounded at these amplitudes."""
    xs, pxs, ys, pys = [], [], [], []
    for r in np.linspace(0.02, 0.2, 12):
        x, px, y, py = nafflib.henon_map_4D(r, 0.0, 0.8 * r, 0.0, 0.28, 0.31, 0.1, 1024)
        xs.append(x), pxs.append(px), ys.append(y), pys.append(py)
    orbits = tuple(np.array(v) for v in (xs, pxs, ys, pys))
    assert all(np.isfinite(v).all() and np.abs(v).max() < 1 for v in orbits)
    return orbits


def test_multiparticle_tunes_henon(henon):
    x, px, y, py = henon
    for a, pa, nominal in ((x, px, 0.28), (y, py, 0.31)):
        ours = compat.multiparticle_tunes(a, pa)
        theirs = nafflib.multiparticle_tunes(a, pa)
        assert_same_kind(ours, theirs)
        assert ours.shape == (a.shape[0],)
        assert np.max(np.abs(ours - theirs)) <= F_NAFFLIB
        # Amplitude detuning is real (not a constant): the test compares moving numbers.
        assert np.ptp(theirs) > 1e-4
        assert np.max(np.abs(theirs - nominal)) < 0.01
    # Real rows (no px): the tune in [0, 0.5].
    ours = compat.multiparticle_tunes(x, window_order=3, processes=1)
    theirs = nafflib.multiparticle_tunes(x, window_order=3)
    assert np.max(np.abs(ours - theirs)) <= F_NAFFLIB
    # processes is a thread count; the result does not depend on it.
    np.testing.assert_array_equal(compat.multiparticle_tunes(x, px, processes=2), compat.multiparticle_tunes(x, px))


# --------------------------------------------------------------------------------------
# Documented NaN and error cases
# --------------------------------------------------------------------------------------


def test_lost_particle_is_nan_with_a_warning(henon):
    x, px = henon[0].copy(), henon[1].copy()
    x[[3, 7], 500:] = np.nan
    px[[3, 7], 500:] = np.nan
    theirs = nafflib.multiparticle_tunes(x, px)
    with pytest.warns(RuntimeWarning, match=r"rows \[3, 7\] have non-finite samples"):
        ours = compat.multiparticle_tunes(x, px)
    assert np.isnan(theirs[[3, 7]]).all() and np.isnan(ours[[3, 7]]).all()
    keep = np.setdiff1d(np.arange(x.shape[0]), [3, 7])
    assert np.max(np.abs(ours[keep] - theirs[keep])) <= F_NAFFLIB

    with pytest.warns(RuntimeWarning, match="non-finite"):
        assert np.isnan(compat.tune(x[3], px[3]))
    with pytest.warns(RuntimeWarning, match=r"rows \[3, 7\] have non-finite"):
        a, f = compat.multiparticle_harmonics(x, px, num_harmonics=2)
    a0, f0 = nafflib.multiparticle_harmonics(x, px, num_harmonics=2)
    assert np.isnan(f[[3, 7]]).all() and np.isnan(f0[[3, 7]]).all()
    assert np.isnan(a[[3, 7]]).all() and np.isnan(a0[[3, 7]]).all()
    assert np.isfinite(f[keep]).all()


def test_zero_series_is_nan_with_a_warning():
    zero = np.zeros(1024)
    # nafflib returns −1/1024 with amplitude 0 (its search's starting point).
    assert nafflib.tune(zero + 0j) == -1 / 1024
    with pytest.warns(RuntimeWarning, match="no line"):
        assert np.isnan(compat.tune(zero))
    with pytest.warns(RuntimeWarning, match=r"rows \[1\] have no line"):
        q = compat.multiparticle_tunes(np.array([np.cos(0.3 * np.arange(1024)), zero]))
    assert q[0] == pytest.approx(0.3 / (2 * np.pi), abs=F_EXACT) and np.isnan(q[1])
    with pytest.warns(RuntimeWarning, match="stopped before"):
        a, f = compat.harmonics(zero, num_harmonics=2)
    assert np.isnan(f).all() and np.isnan(a).all() and a.dtype == np.complex128


def test_more_lines_than_the_data_resolve_are_nan():
    n = 64
    m = naff_rs.max_supported_terms(n, 2)
    z, f, a = signal(n, 1, real=False)
    with pytest.warns(RuntimeWarning) as record:
        amps, freqs = compat.naff(z, num_harmonics=m + 3)
    messages = [str(w.message) for w in record]
    # The clamp, and (one pure line leaves nothing to fit) the early stop.
    assert any(f"resolve at most {m} lines; lines {m + 1} to {m + 3} are NaN" in s for s in messages)
    assert any("stopped before" in s for s in messages)
    assert amps.shape == freqs.shape == (m + 3,)
    assert np.isnan(freqs[m:]).all() and np.isnan(amps[m:]).all()
    assert np.isfinite(freqs[:1]).all()
    assert abs(freqs[0] - f[0]) <= F_EXACT and abs(amps[0] - a[0]) <= A_EXACT


def test_interpolation_and_num_harmonics_fail_like_nafflib_asserts():
    x, _, _ = signal(256, 1, real=True)
    for call in (
        lambda m: m.get_tune(x, interpolation=1),
        lambda m: m.get_tunes(x, 1, 2, 1),
        lambda m: m.get_tunes_all(x, interpolation=2),
        lambda m: m.naff(x + 0j, num_harmonics=0),
    ):
        with pytest.raises(AssertionError):
            call(nafflib)
        with pytest.raises(compat.NafflibArgumentError) as info:
            call(compat)
        assert isinstance(info.value, AssertionError) and isinstance(info.value, ValueError)
    with pytest.raises(AssertionError, match="interpolation = 1: not supported"):
        compat.get_tune(x, interpolation=1)


def test_window_type_other_than_hann_raises():
    x, _, _ = signal(256, 1, real=False)
    with pytest.raises(KeyError):
        nafflib.naff(x, window_type="hamming")
    with pytest.raises(ValueError, match="only 'hann'"):
        compat.naff(x, window_type="hamming")
    assert compat.tune(x, window_type="HANN") == compat.tune(x)


def test_naff_on_a_real_array_is_the_complex_analysis():
    x, f, a = signal(1024, 2, real=True)
    with pytest.raises(TypeError):
        nafflib.naff(x, num_harmonics=4)
    # The members of a pair have equal amplitudes; nafflib orders them by round-off, so
    # both results are compared sorted by frequency.
    ours, theirs, truth = compat.naff(x, num_harmonics=4), nafflib.naff(x.astype(complex), 4), _pairs(f, a)
    a_true, f_true = _by_frequency(truth[1], truth[0])
    check_lines(_by_frequency(*ours), _by_frequency(*theirs), f_true, a_true)


def _by_frequency(amplitudes, frequencies):
    i = np.argsort(frequencies)
    return amplitudes[i], frequencies[i]


def _pairs(f, a):
    """The complex lines of a sum of cosines, strongest pair first: (f, A/2 e^{iφ}), (−f, conj)."""
    freqs, amps = [], []
    for fk, ak in zip(f, a):
        freqs += [fk, -fk]
        amps += [ak / 2, np.conj(ak) / 2]
    return np.array(freqs), np.array(amps)


def test_too_short_series_raises():
    with pytest.raises(naff_rs.InvalidSeriesError, match="too short"):
        compat.tune(np.cos(np.arange(8)))
    with pytest.raises(naff_rs.InvalidSeriesError, match="too short"):
        compat.harmonics(np.cos(np.arange(8)) + 1j)


def test_functions_not_in_the_drop_in():
    for name in ("henon_map", "henon_map_4D", "generate_signal", "dfft", "naff_dfft",
                 "fundamental_frequency", "linear_combinations", "generate_pure_KAM"):
        assert hasattr(nafflib, name)
        with pytest.raises(AttributeError, match="import nafflib itself"):
            getattr(compat, name)
    with pytest.raises(AttributeError):
        compat.no_such_function


def test_hann_is_nafflibs():
    for n in (7, 8, 1000, 1024):
        for order in (0, 1, 2, 3):
            idx = np.arange(n)
            np.testing.assert_allclose(compat.hann(idx, order), nafflib.hann(idx, order), rtol=0, atol=1e-14)
            assert abs(np.mean(compat.hann(idx, order)) - 1) < 1e-13
    np.testing.assert_array_equal(compat.hann(np.arange(16)), compat.hann(np.arange(16), order=1))


def test_signatures_and_defaults_are_nafflibs():
    import inspect

    for name in ("get_tune", "get_tunes", "get_tunes_all", "tune", "harmonics", "naff",
                 "multiparticle_tunes", "multiparticle_harmonics", "hann"):
        assert inspect.signature(getattr(compat, name)) == inspect.signature(getattr(nafflib, name)), name


def test_sys_modules_monkeypatch(monkeypatch):
    x, f, _ = signal(1024, 1, real=True)
    monkeypatch.setitem(sys.modules, "nafflib", compat)
    import nafflib as nl

    assert nl is compat
    assert nl.get_tune(x) == compat.get_tune(x)
    assert abs(nl.get_tune(x) - f[0]) <= F_EXACT
