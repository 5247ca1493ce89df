"""States, predictions and readouts of rcnav.ESN against NumPy written out in the test."""
import threading
import time

import numpy as np
import pytest

import rcnav
from conftest import extended, reference_states


def series(T=700, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(T)
    U = np.column_stack([np.sin(0.11 * t), np.cos(0.037 * t) + 0.1 * rng.standard_normal(T)])
    Y = np.column_stack([np.sin(0.11 * (t + 3)), U[:, 0] * U[:, 1]])
    return U, Y


@pytest.mark.parametrize("fields", [
    dict(units=80, spectral_radius=0.9, leak=0.4, bias=0.3, input_scaling=0.6, ridge=1e-5, seed=3),
    dict(units=60, spectral_radius=0.95, leak=0.7, density=0.1, leak_form="over", ridge=1e-4, seed=4),
    dict(units=50, spectral_radius=0.8, ridge=1e-5, seed=5,
         pools=[{"fraction": 0.5, "rate": 0.1}, {"fraction": 0.5, "rate": 1.0}]),
])
def test_states_and_predictions_equal_numpy(fields):
    U, Y = series()
    esn = rcnav.ESN(**fields).fit(U[:500], Y[:500], warmup=50)
    m = esn.model
    X_ref = reference_states(m, U)
    X = esn.run(U)
    assert X.shape == (700, m.size) and X.dtype == np.float64
    d_states = np.max(np.abs(X - X_ref))
    Y_ref = extended(m, X_ref, U) @ m.Wout
    d_pred = np.max(np.abs(esn.predict(U) - Y_ref))
    print(f"max |states - numpy| {d_states:.2e}, max |predictions - numpy| {d_pred:.2e}")
    assert d_states <= 1e-12
    assert d_pred <= 1e-12


def test_readout_equals_numpy_ridge():
    U, Y = series()
    lam, warmup = 1e-4, 50
    esn = rcnav.ESN(units=80, spectral_radius=0.9, leak=0.5, bias=True, ridge=lam, seed=7).fit(U, Y, warmup=warmup)
    m = esn.model
    Z = extended(m, reference_states(m, U), U)[warmup:]
    P = np.eye(Z.shape[1])
    P[-1, -1] = 0.0  # the bias column is not penalised
    W_ref = np.linalg.solve(Z.T @ Z + lam * P, Z.T @ Y[warmup:])
    rel = np.max(np.abs(m.Wout - W_ref)) / np.max(np.abs(W_ref))
    print(f"Wout vs numpy ridge: relative difference {rel:.2e} (condition {esn.report['condition']:.2e})")
    # W is determined to about condition x 1e-16 relative (kernels/ridge.hpp)
    assert rel <= max(1e-9, 1e-15 * esn.report["condition"])
    assert esn.report["samples"] == 700 - warmup
    assert m.Wout.shape == (m.features, 2)


def test_feedback_model_equals_numpy():
    """Teacher-forced states, the free run of predict() and generate() after a prime."""
    T = 600
    y = 0.8 * np.sin(0.2 * np.arange(T))[:, None]
    esn = rcnav.ESN(units=60, spectral_radius=0.8, feedback=True, feedback_scaling=0.5, bias=0.2, ridge=1e-6,
                    seed=5).fit(None, y, warmup=50)
    m = esn.model
    assert m.inputs == 0 and m.has_feedback
    Wfb, W, Wout = m.Wfb, m.W, m.Wout
    a = m.leak

    def step(x, y_prev):
        x = (1 - a) * x + a * np.tanh(W @ x + Wfb @ y_prev + m.bias)
        z = np.concatenate([x, [1.0]]) if m.feature_names[-1] == "bias" else x
        return x, z @ Wout

    # teacher-forced states (harvest with the teacher)
    X_ref = reference_states(m, np.zeros((T, 0)), teacher=y)
    assert np.max(np.abs(esn.run(None, teacher=y) - X_ref)) <= 1e-12
    # free run from x = 0: predict(steps=...)
    x, y_prev, free = np.zeros(m.size), np.zeros(1), []
    for _ in range(200):
        x, y_prev = step(x, y_prev)
        free.append(y_prev)
    d_free = np.max(np.abs(esn.predict(steps=200) - np.array(free)))
    # generate: prime rows 0..299 teacher-forced, then 100 free steps
    x, y_prev = np.zeros(m.size), np.zeros(1)
    for t in range(300):
        x, _ = step(x, y_prev)
        y_prev = y[t]
    gen = []
    for _ in range(100):
        x, y_prev = step(x, y_prev)
        gen.append(y_prev)
    G = esn.generate(100, prime=y[:300])
    d_gen = np.max(np.abs(G - np.array(gen)))
    print(f"free run vs numpy {d_free:.2e}, generate vs numpy {d_gen:.2e}, "
          f"generate vs the signal {np.max(np.abs(G - y[300:400])):.2e}")
    assert G.shape == (100, 1)
    assert np.std(np.array(free)) > 1e-2  # a run that moves, not a fixed point at zero
    assert d_free <= 1e-12 and d_gen <= 1e-12
    assert np.max(np.abs(G - y[300:400])) < 0.05  # the generator continues the sine


def test_ridge_sfa_fastica_equal_numpy():
    rng = np.random.default_rng(1)
    X = rng.standard_normal((400, 6))
    Y = X @ rng.standard_normal((6, 2)) + 0.01 * rng.standard_normal((400, 2))
    W = rcnav.ridge(X, Y, 0.5, unpenalized=[0])
    P = np.eye(6)
    P[0, 0] = 0
    assert np.max(np.abs(W - np.linalg.solve(X.T @ X + 0.5 * P, X.T @ Y))) <= 1e-12
    # Fortran-ordered float64 maps without a copy; C order is converted: same result
    assert np.array_equal(rcnav.ridge(np.asfortranarray(X), np.asfortranarray(Y), 0.5, [0]), W)

    t = np.linspace(0, 20 * np.pi, 4000)
    slow, fast = np.sin(0.05 * t), np.sin(3.0 * t)
    S = np.column_stack([slow, fast, rng.standard_normal(4000)])
    M = S @ rng.standard_normal((3, 3))
    sfa = rcnav.sfa(M, out_dim=2)
    Ysfa = sfa.transform(M)
    assert np.max(np.abs(Ysfa - ((M - sfa.mean) / sfa.scale) @ sfa.weights)) <= 1e-12
    assert abs(np.corrcoef(Ysfa[:, 0], slow)[0, 1]) > 0.999
    assert np.all(np.diff(sfa.delta) >= 0)

    src = np.column_stack([np.sign(np.sin(0.07 * np.arange(4000))), rng.laplace(size=4000)])
    mix = src @ np.array([[1.0, 0.5], [0.3, 1.0]])
    ica = rcnav.fastica(mix, components=2, seed=3)
    Sica = ica.transform(mix)
    assert np.max(np.abs(Sica - (mix - ica.mean) @ ica.unmixing.T)) <= 1e-12
    C = np.abs(np.corrcoef(Sica.T, src.T)[:2, 2:])
    assert ica.converged and np.all(C.max(axis=1) > 0.99)


def test_outputs_are_numpy_float64_time_along_rows():
    U, Y = series(200)
    esn = rcnav.ESN(units=20, seed=1).fit(U, Y, warmup=10)
    out = esn.predict(U)
    assert out.shape == (200, 2) and out.dtype == np.float64
    # the engine's column-major result handed over without a copy
    assert out.flags["F_CONTIGUOUS"] and not out.flags["OWNDATA"]
    # lists of sequences give lists; a 1-D input is one column
    assert [a.shape for a in esn.run([U[:50], U[:80]])] == [(50, 20), (80, 20)]
    esn1 = rcnav.ESN(units=20, seed=1).fit(U[:, 0], Y[:, 0], warmup=10)
    assert esn1.predict(U[:, 0]).shape == (200, 1)


def main_thread_runs_during(call):
    """How often the main thread ran a Python loop while `call` ran in another thread, and how
    long the call took. With the GIL held the main thread cannot run until the call returns
    (checked: a call that holds it let the main thread run 5 times in 1 s)."""
    started, done, took = threading.Event(), threading.Event(), []

    def work():
        started.set()
        t0 = time.perf_counter()
        call()
        took.append(time.perf_counter() - t0)
        done.set()

    thread = threading.Thread(target=work)
    thread.start()
    started.wait()
    n = 0
    while not done.is_set():
        n += 1
        time.sleep(0.001)
    thread.join()
    return n, took[0]


def test_the_gil_is_released_during_long_calls():
    model = rcnav.Model.from_spec(rcnav.spec(size=200, seed=2), 1, 0)
    t0 = time.perf_counter()
    model.harvest(np.zeros((2000, 1)))
    rows = int(2000 * 0.5 / max(time.perf_counter() - t0, 1e-4))  # a call of about 0.5 s
    U = np.sin(0.1 * np.arange(min(max(rows, 2000), 200000)))[:, None]
    for name, call in [("harvest", lambda: model.harvest(U)),
                       ("from_spec", lambda: rcnav.Model.from_spec(rcnav.spec(size=1000, seed=2), 1, 0))]:
        n, took = main_thread_runs_during(call)
        print(f"main thread ran {n} times during a {took:.2f} s {name}")
        assert took > 0.1 and n >= 20


def test_external_weights_and_float32_inputs():
    rng = np.random.default_rng(4)
    n = 30
    W = rng.standard_normal((n, n))
    W *= 0.9 / np.max(np.abs(np.linalg.eigvals(W)))
    Win, b = rng.uniform(-0.5, 0.5, (n, 2)), rng.uniform(-0.1, 0.1, n)
    m = rcnav.Model.from_weights(rcnav.spec(warmup=10), W, Win, np.zeros((0, 0)), b, np.array([0.3]), 1)
    assert np.array_equal(m.W, W) and np.array_equal(m.Win, Win) and np.array_equal(m.bias, b)
    U, _ = series(300)
    X = m.harvest(U.astype(np.float32))  # converted to float64 on the way in
    assert np.max(np.abs(X - reference_states(m, U.astype(np.float32).astype(np.float64)))) <= 1e-12


def test_generate_with_external_inputs_equals_numpy():
    T = 500
    t = np.arange(T)
    u = np.cos(0.05 * t)[:, None]
    y = (0.5 * np.sin(0.2 * t) * u[:, 0])[:, None]
    esn = rcnav.ESN(units=40, spectral_radius=0.8, feedback=True, feedback_scaling=0.3, input_scaling=0.5,
                    ridge=1e-6, seed=8).fit(u, y, warmup=30)
    m = esn.model
    W, Win, Wfb, Wout, a = m.W, m.Win, m.Wfb, m.Wout, m.leak
    x, v = np.zeros(m.size), np.zeros(1)
    for k in range(200):  # prime: inputs and teacher rows 0..199
        x = (1 - a) * x + a * np.tanh(W @ x + Win @ u[k] + Wfb @ v)
        v = y[k]
    ref = []
    for k in range(200, 260):  # free: the network's own output fed back
        x = (1 - a) * x + a * np.tanh(W @ x + Win @ u[k] + Wfb @ v)
        v = np.concatenate([x, u[k], [1.0]]) @ Wout
        ref.append(v)
    G = esn.generate(60, prime=y[:200], prime_inputs=u[:200], inputs=u[200:260])
    assert np.max(np.abs(G - np.array(ref))) <= 1e-12
    with pytest.raises(ValueError, match="inputs: shape 0 x 0, need 60 x 1"):
        esn.generate(60, prime=y[:200], prime_inputs=u[:200])


def test_the_documented_defaults_are_the_engines():
    """docs/python.md and ESN's docstring list the engine's ReservoirSpec defaults."""
    d = rcnav.ESN.defaults()
    assert {k: d[k] for k in ("size", "spectral_radius", "leak", "input_scaling", "reservoir_fraction",
                              "input_fraction", "bias", "bias_scaling", "ridge", "seed", "warmup",
                              "feedback")} == {
        "size": "400", "spectral_radius": "0.99", "leak": "1.0", "input_scaling": "0.2",
        "reservoir_fraction": "1.0", "input_fraction": "0.3", "bias": "false", "bias_scaling": "0.2",
        "ridge": "1e-06", "seed": "1", "warmup": "100", "feedback": "false"}
    assert rcnav.ESN().get_params() == d
