"""naff_rs.dask: the same numbers as the in-process calls, on the local scheduler and on a
LocalCluster of worker processes."""

import numpy as np
import pytest

dask = pytest.importorskip("dask")
da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")

import naff_rs  # noqa: E402
import naff_rs.dask as nd  # noqa: E402
from naff_rs import _naff  # noqa: E402

P, N = 256, 1024


def truth(p=P):
    """The analytic tunes of the two lines of each particle (they vary with the index)."""
    j = np.arange(p)
    q1 = 0.21 + 0.1 * j / p  # strongest, amplitude 1
    q2 = 0.42 - 0.05 * j / p  # amplitude 0.25, at least 0.06 cycles (60 bins) from q1
    return q1, q2


def signals(p=P, n=N):
    """z = x − i·px = e^{2πi q1 t} + 0.25 e^{i(2πi q2 t + φ_j)}: exact quasi-periodic orbits."""
    q1, q2 = truth(p)
    t = np.arange(n)
    phi = 0.7 + 0.01 * np.arange(p)
    z = np.exp(2j * np.pi * q1[:, None] * t) + 0.25 * np.exp(1j * (2 * np.pi * q2[:, None] * t + phi[:, None]))
    return z, z.real.copy(), -z.imag


Z, X, PX = signals()

# The tunes are checked against the analytic q1 within 1e-6 cycles: 1/1000 of the
# resolution 1/N, far above the leakage bias of a Hann (p = 1) window from a line 0.25 as
# strong 60 or more bins away, far below the 4e-4 cycles between neighbouring particles
# (a row put in the wrong place fails).
TUNE_TOL = 1e-6

CHUNKINGS = {
    "one block": ((P,), (N,)),
    "equal blocks": (64, N),
    "unequal blocks": ((10, 100, 46, 100), (N,)),
    "turns split (rechunked)": ((100, 156), (300, 300, 424)),
}


def dask_of(a, chunks):
    return da.from_array(a, chunks=chunks)


# --------------------------------------------------------------------------- local scheduler


@pytest.mark.parametrize("chunks", CHUNKINGS.values(), ids=CHUNKINGS.keys())
def test_tunes_equal_in_process(chunks):
    q1, _ = truth()
    ref_z = naff_rs.tunes(Z)
    ref_x = naff_rs.tunes(X)
    ref_xp = naff_rs.tunes(X, PX)
    np.testing.assert_array_equal(nd.tunes(dask_of(Z, chunks)).compute(), ref_z)
    np.testing.assert_array_equal(nd.tunes(dask_of(X, chunks)).compute(), ref_x)
    # px in other chunks than x: brought to x's.
    got = nd.tunes(dask_of(X, chunks), dask_of(PX, (50, 512)))
    assert got.chunks[0] == dask_of(X, chunks).chunks[0]
    np.testing.assert_array_equal(got.compute(), ref_xp)
    # ... and the right numbers.
    np.testing.assert_allclose(ref_xp, q1, rtol=0, atol=TUNE_TOL)
    np.testing.assert_allclose(ref_x, q1, rtol=0, atol=TUNE_TOL)


def test_tunes_numpy_input_and_window():
    np.testing.assert_array_equal(nd.tunes(X, PX, window_order=2).compute(), naff_rs.tunes(X, PX, window_order=2))


@pytest.mark.parametrize("chunks", CHUNKINGS.values(), ids=CHUNKINGS.keys())
def test_fundamental_equal_in_process(chunks):
    q1, _ = truth()
    f_ref, a_ref = _naff.fundamental(X, PX, 1, 2, None, False)
    f = nd.fundamental(dask_of(X, chunks), dask_of(PX, chunks))
    np.testing.assert_array_equal(f.compute(), f_ref)
    f, a = nd.fundamental(dask_of(X, chunks), dask_of(PX, chunks), return_amplitude=True)
    f, a = dask.compute(f, a)
    np.testing.assert_array_equal(f, f_ref)
    np.testing.assert_array_equal(a, a_ref)
    # Real and complex series, other options.
    f_ref, a_ref = _naff.fundamental(Z, None, 2, 4, None, False)
    f, a = nd.fundamental(dask_of(Z, chunks), window_order=2, padding=4, return_amplitude=True)
    f, a = dask.compute(f, a)
    np.testing.assert_array_equal(f, f_ref)
    np.testing.assert_array_equal(a, a_ref)
    np.testing.assert_array_equal(nd.fundamental(dask_of(X, chunks)).compute(), _naff.fundamental(X, None, 1, 2, None, False)[0])
    # The strongest line, amplitude 1 and phase 0 at the first turn (up to the other
    # line's leakage, ≲ 1e-6 for the Hann window 60 bins away).
    np.testing.assert_allclose(f, q1, rtol=0, atol=TUNE_TOL)
    np.testing.assert_allclose(a, 1.0, rtol=0, atol=1e-5)


@pytest.mark.parametrize("chunks", [(64, N), ((100, 156), (512, 512))], ids=["blocks", "turns split"])
def test_decompose_equal_in_process(chunks):
    q1, q2 = truth()
    ref = naff_rs.decompose_many(Z, 0.5, 3.0, terms=3, window_order=2)
    got = nd.decompose(dask_of(Z, chunks), 0.5, 3.0, terms=3, window_order=2)
    assert got.dtype == object and got.shape == (P,)
    got = got.compute()
    assert len(got) == P
    assert all(isinstance(d, naff_rs.Decomposition) for d in got)
    assert all(g == r for g, r in zip(got, ref))
    # The lines: q1 then q2, in cycles per sample = frequency_cycles · dt.
    np.testing.assert_allclose([d.frequency_cycles[0] * 0.5 for d in got], q1, rtol=0, atol=TUNE_TOL)
    np.testing.assert_allclose([d.frequency_cycles[1] * 0.5 for d in got], q2, rtol=0, atol=TUNE_TOL)


def _harmonics_reference(x, terms, dt, cycles, **options):
    decs = naff_rs.decompose_many(x, dt, terms=terms, **options)
    freq = np.full((len(decs), terms), np.nan)
    amp = np.full((len(decs), terms), np.nan + 1j * np.nan)
    for i, d in enumerate(decs):
        freq[i, : len(d)] = d.frequency_cycles if cycles else d.frequency
        amp[i, : len(d)] = d.complex_amplitude
    return freq, amp, decs


@pytest.mark.parametrize("cycles", [False, True])
def test_harmonics_nan_padded(cycles):
    q1, q2 = truth()
    ref_f, ref_a, decs = _harmonics_reference(X, 5, 2.0, cycles)
    f, a = nd.harmonics(dask_of(X, ((100, 156), (512, 512))), terms=5, dt=2.0, cycles=cycles)
    assert f.shape == a.shape == (P, 5) and f.dtype == np.float64 and a.dtype == np.complex128
    f, a = dask.compute(f, a)
    np.testing.assert_array_equal(f, ref_f)
    np.testing.assert_array_equal(a, ref_a)
    # Two exact lines: the engine stops there, the other three columns are NaN.
    counts = np.isfinite(f).sum(axis=1)
    np.testing.assert_array_equal(counts, [len(d) for d in decs])
    assert (counts == 2).all()
    assert np.isnan(f[:, 2:]).all() and np.isnan(a[:, 2:]).all()
    unit = 1.0 if cycles else 2 * np.pi
    np.testing.assert_allclose(f[:, 0] * 2.0 / unit, q1, rtol=0, atol=TUNE_TOL)
    np.testing.assert_allclose(f[:, 1] * 2.0 / unit, q2, rtol=0, atol=TUNE_TOL)
    np.testing.assert_allclose(np.abs(a[:, :2]), [[1.0, 0.25]] * P, rtol=0, atol=1e-6)


def test_never_called_on_dummy_data(monkeypatch):
    calls = []

    def spy(name):
        block = getattr(nd, name)

        def wrapper(x, *args, **kwargs):
            calls.append((name, np.shape(x)) + tuple(np.shape(a) for a in args))
            return block(x, *args, **kwargs)

        monkeypatch.setattr(nd, name, wrapper)

    for name in ("_tunes_block", "_fundamental_block", "_decompose_block", "_harmonics_block"):
        spy(name)
    x = dask_of(X, ((100, 156), (512, 512)))
    px = dask_of(PX, (64, N))
    q = nd.tunes(x, px)
    f = nd.fundamental(x, px)
    fa = nd.fundamental(x, return_amplitude=True)
    d = nd.decompose(x, terms=2)
    h = nd.harmonics(x, terms=3)
    assert calls == [], "a block function ran while the graph was being built"
    for arr, dtype in ((q, np.float64), (f, np.float64), (fa[0], np.float64), (fa[1], np.complex128),
                       (d, object), (h[0], np.float64), (h[1], np.complex128)):
        assert arr.dtype == dtype
        assert isinstance(arr._meta, np.ndarray) and arr._meta.dtype == dtype and arr._meta.size == 0
    dask.compute(q, f, *fa, d, *h)
    # One call a block, on real blocks: whole rows, the turns in one piece.
    assert sorted(c[1] for c in calls if c[0] == "_tunes_block") == [(100, N), (156, N)]
    assert all(c[1:] == ((100, N), (100, N)) or c[1:] == ((156, N), (156, N)) for c in calls if c[0] == "_tunes_block")
    assert len([c for c in calls if c[0] == "_fundamental_block"]) == 4  # fa: once for both outputs
    assert len([c for c in calls if c[0] == "_harmonics_block"]) == 2
    assert all(c[1] in ((100, N), (156, N)) for c in calls)


def test_threads_per_task(monkeypatch):
    seen = []
    real = nd._tunes

    def recording(*args, n_threads=None, **kwargs):
        seen.append(n_threads)
        return real(*args, n_threads=n_threads, **kwargs)

    monkeypatch.setattr(nd, "_tunes", recording)
    x = dask_of(X, 32)
    ref = naff_rs.tunes(X)
    # The threaded scheduler: one engine thread a task.
    np.testing.assert_array_equal(nd.tunes(x).compute(scheduler="threads"), ref)
    assert seen == [1] * 8
    seen.clear()
    # The synchronous scheduler runs one task at a time in this thread: every core.
    np.testing.assert_array_equal(nd.tunes(x).compute(scheduler="sync"), ref)
    assert seen == [None] * 8
    seen.clear()
    # The user's choice wins.
    np.testing.assert_array_equal(nd.tunes(x, n_threads=2).compute(scheduler="threads"), ref)
    assert seen == [2] * 8
    assert nd.task_threads() is None  # the main thread, outside any worker
    assert nd.task_threads(3) == 3
    with pytest.raises(naff_rs.InvalidOptionError, match="n_threads"):
        nd.task_threads(0)


def misaligned(a):
    """A copy of ``a`` at an address one byte past an 8-byte boundary (numpy: not ALIGNED),
    as distributed's deserialisation can deliver a block."""
    buf = np.zeros(a.nbytes + 1, dtype=np.uint8)
    out = np.frombuffer(buf.data, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    out[...] = a
    assert not out.flags.aligned and out.flags.c_contiguous
    return out


def test_misaligned_blocks():
    # The block functions as a worker runs them, on blocks as deserialisation can leave them.
    x, px, z = misaligned(X[:64]), misaligned(PX[:64]), misaligned(Z[:64])
    q = nd._tunes_block(x, px, window_order=1, terms=1, on_error="raise", n_threads=None)
    np.testing.assert_array_equal(q, naff_rs.tunes(X[:64], PX[:64]))
    f = nd._fundamental_block(z, window_order=1, padding=2, n_threads=None, nan_on_error=False, amplitude=False)
    np.testing.assert_array_equal(f, _naff.fundamental(Z[:64], None, 1, 2, None, False)[0])
    d = nd._decompose_block(x, dt=1.0, t0=0.0, n_threads=None, options={"terms": 2, "window_order": 1})
    assert all(g == r for g, r in zip(d, naff_rs.decompose_many(X[:64], terms=2)))
    h = nd._harmonics_block(z, terms=2, dt=1.0, t0=0.0, cycles=False, n_threads=None, options={"window_order": 1})
    np.testing.assert_array_equal(h[:, :2].real, _harmonics_reference(Z[:64], 2, 1.0, False)[0])


def test_lost_particle():
    x = X.copy()
    x[123, 400] = np.nan  # in the block of rows 100..149
    xd = dask_of(x, 50)
    q = nd.tunes(xd)  # lazy: nothing raised yet
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 123: sample 400 is not finite"):
        q.compute()
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 123: "):
        nd.tunes(xd, dask_of(PX, 50)).compute()
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 123: "):
        nd.fundamental(xd).compute()
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 123: "):
        nd.decompose(xd).compute()
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 123: "):
        dask.compute(*nd.harmonics(xd, terms=2))
    # NaN for that particle only, the others unchanged.
    want = naff_rs.tunes(X)
    want[123] = np.nan
    np.testing.assert_array_equal(nd.tunes(xd, on_error="nan").compute(), want)
    np.testing.assert_array_equal(nd.tunes(x, on_error="nan").compute(), want)
    f = nd.fundamental(xd, nan_on_error=True).compute()
    want = _naff.fundamental(X, None, 1, 2, None, False)[0]
    want[123] = np.nan
    np.testing.assert_array_equal(f, want)


def test_bad_arguments():
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"x has shape \(1024,\)"):
        nd.tunes(da.from_array(X[0]))
    with pytest.raises(naff_rs.InvalidSeriesError, match="px has shape"):
        nd.tunes(X, PX[:10])
    with pytest.raises(naff_rs.InvalidSeriesError, match="px is complex"):
        nd.fundamental(X, Z)
    with pytest.raises(naff_rs.InvalidSeriesError, match="x is complex and px is given"):
        nd.tunes(Z, PX)
    with pytest.raises(naff_rs.InvalidSeriesError, match="dtype <U1"):
        nd.tunes(np.array([["a"] * 8] * 2))
    with pytest.raises(naff_rs.InvalidOptionError, match="on_error"):
        nd.tunes(X, on_error="skip")
    with pytest.raises(naff_rs.InvalidOptionError, match="unknown option 'term'"):
        nd.decompose(X, term=3)
    with pytest.raises(naff_rs.InvalidOptionError, match="at most 256"):
        nd.harmonics(X, terms=257)
    with pytest.raises(naff_rs.InvalidOptionError, match="terms"):
        nd.harmonics(X, terms=0)
    with pytest.raises(naff_rs.InvalidOptionError, match="n_threads"):
        nd.tunes(X, n_threads=0)


# --------------------------------------------------------------------------- LocalCluster


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    c = distributed.Client(cluster, set_as_default=False)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


CLUSTER_CHUNKS = ((40, 100, 116), (512, 512))


def test_cluster_tunes_and_fundamental(client):
    x, px, z = dask_of(X, CLUSTER_CHUNKS), dask_of(PX, 64), dask_of(Z, CLUSTER_CHUNKS)
    q_xp, q_z, q_x, (f, a) = dask.compute(
        nd.tunes(x, px), nd.tunes(z), nd.tunes(x), nd.fundamental(x, px, return_amplitude=True),
        scheduler=client,
    )
    np.testing.assert_array_equal(q_xp, naff_rs.tunes(X, PX))
    np.testing.assert_array_equal(q_z, naff_rs.tunes(Z))
    np.testing.assert_array_equal(q_x, naff_rs.tunes(X))
    f_ref, a_ref = _naff.fundamental(X, PX, 1, 2, None, False)
    np.testing.assert_array_equal(f, f_ref)
    np.testing.assert_array_equal(a, a_ref)


def test_cluster_decompose_and_harmonics(client):
    z = dask_of(Z, CLUSTER_CHUNKS)
    decs, f, a = dask.compute(nd.decompose(z, 0.5, terms=4), *nd.harmonics(z, terms=4, dt=0.5), scheduler=client)
    ref = naff_rs.decompose_many(Z, 0.5, terms=4)
    assert len(decs) == P
    assert all(isinstance(d, naff_rs.Decomposition) and d == r for d, r in zip(decs, ref))
    ref_f, ref_a, _ = _harmonics_reference(Z, 4, 0.5, False)
    np.testing.assert_array_equal(f, ref_f)
    np.testing.assert_array_equal(a, ref_a)


def test_cluster_one_thread_per_task(client):
    assert nd.task_threads() is None  # here, in the client's main thread
    futures = [client.submit(nd.task_threads, pure=False, workers=[w]) for w in client.scheduler_info()["workers"]]
    assert client.gather(futures) == [1, 1]
    assert list(client.run(nd.task_threads).values()) == [1, 1]
    assert client.submit(nd.task_threads, 4, pure=False).result() == 4


def test_cluster_lost_particle(client):
    x = X.copy()
    x[201, 7] = np.inf
    xd = dask_of(x, CLUSTER_CHUNKS)
    with pytest.raises(naff_rs.InvalidSeriesError, match=r"^row 201: sample 7 is not finite"):
        nd.tunes(xd).compute(scheduler=client)
    q = nd.tunes(xd, on_error="nan").compute(scheduler=client)
    want = naff_rs.tunes(X)
    want[201] = np.nan
    np.testing.assert_array_equal(q, want)
