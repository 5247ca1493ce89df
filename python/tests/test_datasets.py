"""rcnav.datasets: the engine's benchmark series from Python, against the Euler recurrence and
the NARMA recurrence written out in NumPy."""
import numpy as np
import pytest

import rcnav


def mackey_glass_reference(n, tau=17, dt=0.1, sub=10, x0=1.2):
    d = round(tau / dt)
    x = [x0] * (d + 1)
    for _ in range(n * sub):
        x.append(x[-1] + dt * (0.2 * x[-d - 1] / (1 + x[-d - 1] ** 10) - 0.1 * x[-1]))
    return np.array(x[d::sub][:n])


def test_mackey_glass_matches_the_euler_recurrence():
    x = rcnav.datasets.mackey_glass(300)
    ref = mackey_glass_reference(300)
    assert x.shape == (300,)
    # Chaotic: rounding differences (fused multiply-adds) grow slowly; 300 time units stay close.
    assert np.max(np.abs(x - ref)) < 1e-9
    assert 0.2 < x.min() and x.max() < 1.45


def test_narma_follows_its_recurrence():
    u, y = rcnav.datasets.narma(1000, order=10, seed=3)
    assert u.min() >= 0 and u.max() <= 0.5
    for t in range(9, 999):
        expected = 0.3 * y[t] + 0.05 * y[t] * y[t - 9:t + 1].sum() + 1.5 * u[t - 9] * u[t] + 0.1
        assert y[t + 1] == pytest.approx(expected, rel=1e-13)


def test_bad_options_raise_value_error_with_the_field():
    with pytest.raises(ValueError, match="mackey_glass.dt"):
        rcnav.datasets.mackey_glass(10, dt=0.3)
    with pytest.raises(ValueError, match="narma.order"):
        rcnav.datasets.narma(10, order=0)
