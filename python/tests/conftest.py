"""Shared helpers of rcnav's Python tests (run by CTest: python/pytest, see python/CMakeLists.txt).

CTest sets PYTHONPATH to the built package (build/<preset>/python), RCNAV_PYTHON_FIXTURE to the
C++ program that saves models with the engine alone, and RCNAV_SOURCE_DIR. Run by hand:
  PYTHONPATH=build/release/python RCNAV_PYTHON_FIXTURE=build/release/python/rcnav_python_fixture \\
    /usr/bin/python3 -m pytest python/tests
"""
import os
import pathlib

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("RCNAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def reference_states(model, U, teacher=None):
    """The leaky-tanh update of docs/engine.md written out with the model's weights:
    x_t = (1 - a) x_{t-1} + a tanh(W x_{t-1} + Win u_t + Wfb y_{t-1} + b)   ("after")
    x_t = tanh((1 - a) x_{t-1} + a (W x_{t-1} + Win u_t + Wfb y_{t-1} + b))  ("over")
    from x_{-1} = 0, y_{-1} = 0; y_{t-1} = teacher row t - 1."""
    W, Win, Wfb, b, a = model.W, model.Win, model.Wfb, model.bias, model.leak
    T = U.shape[0]
    x = np.zeros(model.size)
    y_prev = np.zeros(model.outputs)
    X = np.empty((T, model.size))
    for t in range(T):
        pre = W @ x + Win @ U[t]
        if Wfb.shape[1]:
            pre = pre + Wfb @ y_prev
        if b.size:
            pre = pre + b
        if model.leak_form == "after":
            x = (1 - a) * x + a * np.tanh(pre)
        else:
            assert model.leak_form == "over"
            x = np.tanh((1 - a) * x + a * pre)
        X[t] = x
        if teacher is not None:
            y_prev = teacher[t]
    return X


def extended(model, X, U, Y_prev=None):
    """z = (x, u, [y_prev], 1) of the model's readout layout (its feature_names)."""
    parts = [X]
    names = model.feature_names
    if any(n.startswith("input") for n in names):
        parts.append(U)
    if any(n.startswith("output feedback") for n in names):
        parts.append(Y_prev)
    if names and names[-1] == "bias":
        parts.append(np.ones((X.shape[0], 1)))
    return np.hstack(parts)


@pytest.fixture(scope="session")
def fixture_exe():
    exe = os.environ.get("RCNAV_PYTHON_FIXTURE")
    if not exe or not os.path.exists(exe):
        pytest.fail("RCNAV_PYTHON_FIXTURE must name the built rcnav_python_fixture (CTest sets it)")
    return exe
