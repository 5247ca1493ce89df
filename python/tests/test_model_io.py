"""Model folders: written by the C++ engine, read in Python, and the other way round."""
import json
import os
import subprocess

import numpy as np
import pytest

import rcnav
from conftest import extended, reference_states


@pytest.fixture(scope="module")
def cpp_models(tmp_path_factory, fixture_exe):
    out = tmp_path_factory.mktemp("cpp_models")
    subprocess.run([fixture_exe, str(out)], check=True)
    return out


def test_a_model_saved_by_cpp_loads_and_predicts_the_same(cpp_models):
    m = rcnav.Model.load(cpp_models / "plain")
    assert (m.size, m.inputs, m.outputs, m.trained) == (120, 2, 2, True)
    assert (cpp_models / "plain" / "W.mtx").exists()  # a sparse W (5 % of the entries)
    U = np.load(cpp_models / "plain_U.npy")
    d_states = np.max(np.abs(m.harvest(U) - np.load(cpp_models / "plain_X.npy")))
    d_pred = np.max(np.abs(m.predict(U) - np.load(cpp_models / "plain_Y.npy")))
    print(f"C++ model in Python: states {d_states:.2e}, predictions {d_pred:.2e}")
    assert d_states <= 1e-12 and d_pred <= 1e-12
    # and the weights it holds are the ones numpy reads from the folder
    assert np.max(np.abs(reference_states(m, U) - np.load(cpp_models / "plain_X.npy"))) <= 1e-12
    assert np.array_equal(m.Wout, np.load(cpp_models / "plain" / "Wout.npy"))
    assert np.array_equal(m.Win, np.load(cpp_models / "plain" / "Win.npy"))


def test_a_feedback_model_saved_by_cpp_runs_free_the_same(cpp_models):
    m = rcnav.Model.load(cpp_models / "feedback")
    assert m.has_feedback and m.inputs == 0
    d = np.max(np.abs(m.predict(None, steps=150) - np.load(cpp_models / "feedback_Y.npy")))
    assert d <= 1e-12
    esn = rcnav.ESN.load(cpp_models / "feedback")
    assert esn.generate(20, prime=np.load(cpp_models / "feedback_Y.npy")[:50]).shape == (20, 1)


def test_a_model_saved_by_python_loads_back_in_python_and_cpp(tmp_path, fixture_exe):
    t = np.arange(500)
    U = np.column_stack([np.sin(0.1 * t), np.cos(0.07 * t)])
    Y = np.sin(0.1 * (t + 1))[:, None]
    esn = rcnav.ESN(units=40, spectral_radius=0.9, leak=0.6, bias=0.1, ridge=1e-6, seed=9).fit(U, Y, warmup=20)
    folder = tmp_path / "py_model"
    esn.save(folder)
    info = json.loads((folder / "model.json").read_text())
    assert info["format_version"] == 2
    back = rcnav.Model.load(folder)
    assert np.array_equal(back.W, esn.model.W) and np.array_equal(back.Wout, esn.model.Wout)
    assert np.array_equal(back.predict(U), esn.predict(U))
    assert back.spec == esn.model.spec and back.spec.get("warmup") == "20"
    # the C++ engine alone (load_model + predict) gives the same predictions
    np.save(tmp_path / "U.npy", U)
    subprocess.run([fixture_exe, "load", str(folder), str(tmp_path / "U.npy"), str(tmp_path / "Y.npy")], check=True)
    d = np.max(np.abs(np.load(tmp_path / "Y.npy") - esn.predict(U)))
    print(f"Python model in C++: predictions {d:.2e}")
    assert d <= 1e-12
    # numpy alone reads the folder: Y = Z @ Wout with Wout.npy (features, outputs)
    W = np.load(folder / "W.npy")
    Win, b = np.load(folder / "Win.npy"), np.load(folder / "bias.npy")
    a = np.load(folder / "leak.npy")
    x, rows = np.zeros(40), []
    for u in U:
        x = (1 - a) * x + a * np.tanh(W @ x + Win @ u + b)
        rows.append(x.copy())
    Yn = extended(back, np.array(rows), U) @ np.load(folder / "Wout.npy")
    assert np.max(np.abs(Yn - esn.predict(U))) <= 1e-12


def test_missing_and_malformed_folders(tmp_path):
    with pytest.raises(OSError, match="model.json"):
        rcnav.Model.load(tmp_path / "nothing-here")
    folder = tmp_path / "bad"
    rcnav.ESN(units=10, seed=1).fit(np.zeros((50, 1)), np.zeros((50, 1)), warmup=5).save(folder)
    (folder / "model.json").write_text("{ not json")
    with pytest.raises(ValueError, match="model.json"):
        rcnav.Model.load(folder)
