"""A real client: xtrack's amplitude detuning with naff_rs.compat.nafflib as nafflib.

xtrack (``Line.get_amplitude_detuning_coefficients``, xtrack/line.py) imports nafflib
inside the method and calls only ``get_tune``, on the mean-subtracted turn-by-turn
positions of four particles:

    import nafflib as nl
    ...
    mon.x-=mon.x.mean(axis=1,keepdims=True)
    mon.y-=mon.y.mean(axis=1,keepdims=True)

    for ii in range(len(qx)):
        qx[ii] = np.abs(nl.get_tune(mon.x[ii, :]))
        qy[ii] = np.abs(nl.get_tune(mon.y[ii, :]))

    det_xx = (qx[1] - qx[0]) / (Jx_2 - Jx_1)

Precision: the actions are tiny (ΔJ = (0.2² − 0.1²)·ε_geo/2 ≈ 2.0e-12 m at
ε_n = 1e-6, 7 TeV), so a tune difference δq moves a coefficient by ~2δq/ΔJ: tunes
agreeing to 1e-10 would only bound the coefficients to ~100 (2.5 %). The two tune
estimates are the same maximum of the windowed energy, converged to round-off, so the
test asserts the tunes themselves to 1e-12 (measured: ~2e-16) and the coefficients to
2·1e-12/ΔJ ≈ 1 (2.5e-4 relative). Both are also checked against first-order
perturbation theory for a thin octupole, dQx/dJx = β²·K3L/(16π) and
dQx/dJy = −2·β²·K3L/(16π) (β = 10 m, K3L = 2000 m⁻³: 3978.87), to 1e-5 relative.

Needs xsuite (``pip install xsuite``); skipped when xtrack is not installed.
"""

import sys

import numpy as np
import pytest

xt = pytest.importorskip("xtrack")
nafflib = pytest.importorskip("nafflib")

from naff_rs.compat import nafflib as compat  # noqa: E402

BETA, K3L = 10.0, 2000.0
TUNE_AGREEMENT = 1e-12


@pytest.fixture(scope="module")
def line():
    ring = xt.Line(
        elements=[
            xt.LineSegmentMap(qx=0.28, qy=0.31, betx=BETA, bety=BETA, length=100),
            xt.Multipole(knl=[0, 0, 0, K3L]),
        ]
    )
    ring.particle_ref = xt.Particles(p0c=7e12, mass0=xt.PROTON_MASS_EV)
    return ring


def delta_action(line, nemitt=1e-6, a1=0.1, a2=0.2):
    """Jx_2 − Jx_1 as xtrack computes it (same for y)."""
    ref = line.particle_ref._xobject
    gemitt = nemitt / ref.beta0[0] / ref.gamma0[0]
    return (a2**2 - a1**2) * gemitt / 2


def test_amplitude_detuning_with_compat_nafflib(line, monkeypatch):
    monkeypatch.setitem(sys.modules, "nafflib", nafflib)
    with_nafflib = line.get_amplitude_detuning_coefficients()
    mon = line.record_last_track  # the (mean-subtracted) series nafflib was given
    series = [mon.x[i, :].copy() for i in range(4)] + [mon.y[i, :].copy() for i in range(4)]

    monkeypatch.setitem(sys.modules, "nafflib", compat)
    with_compat = line.get_amplitude_detuning_coefficients()
    monkeypatch.setitem(sys.modules, "nafflib", nafflib)

    # The tunes of the tracked series agree to round-off.
    for s in series:
        assert abs(compat.get_tune(s) - nafflib.get_tune(s)) <= TUNE_AGREEMENT

    d_j = delta_action(line)
    tolerance = 2 * TUNE_AGREEMENT / d_j
    assert 0.5 < tolerance < 2  # the bound derived in the module docstring
    analytic = BETA**2 * K3L / (16 * np.pi)
    expected = {"det_xx": analytic, "det_yy": analytic, "det_xy": -2 * analytic, "det_yx": -2 * analytic}
    assert set(with_compat) == set(with_nafflib) == set(expected)
    for key, value in expected.items():
        assert abs(with_compat[key] - with_nafflib[key]) <= tolerance, key
        assert abs(with_nafflib[key] - value) <= 1e-5 * abs(value), key
        assert abs(with_compat[key] - value) <= 1e-5 * abs(value), key
