"""The rcnav command line and the Python module on the same files: a model folder the CLI
writes (harvest --spec --save-weights) loads in Python, and the files of a folder Python
writes drive `rcnav harvest` and `rcnav predict` to the same numbers."""
import os
import subprocess

import numpy as np
import pytest

import rcnav
from conftest import extended


@pytest.fixture(scope="module")
def cli():
    exe = os.environ.get("RCNAV_EXE")
    if not exe or not os.path.exists(exe):
        pytest.fail("RCNAV_EXE must name the built rcnav executable (CTest sets it)")
    return lambda *args: subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True)


def inputs(T=400):
    t = np.arange(T)
    return np.column_stack([np.sin(0.1 * t), np.cos(0.05 * t)])


def test_a_folder_written_by_the_cli_loads_in_python(tmp_path, cli):
    (tmp_path / "spec.toml").write_text("size = 70\nspectral_radius = 0.9\nleak = 0.5\nbias = true\nseed = 21\n")
    U = inputs()
    np.save(tmp_path / "U.npy", U)
    cli("harvest", "--spec", tmp_path / "spec.toml", "--u", tmp_path / "U.npy",
        "--save-weights", tmp_path / "model", "--out", tmp_path / "X.npy")
    m = rcnav.Model.load(tmp_path / "model")
    assert (m.size, m.inputs, m.trained) == (70, 2, False)
    d = np.max(np.abs(m.harvest(U) - np.load(tmp_path / "X.npy")))
    assert d <= 1e-12
    # the same spec in Python draws the same weights
    py = rcnav.Model.from_spec(rcnav.spec(size=70, spectral_radius=0.9, leak=0.5, bias=True, seed=21), 2, 0)
    assert np.array_equal(py.W, m.W) and np.array_equal(py.Win, m.Win) and np.array_equal(py.bias, m.bias)


def test_the_cli_runs_a_folder_written_by_python(tmp_path, cli):
    U = inputs()
    Y = np.sin(0.1 * (np.arange(400) + 2))[:, None]
    esn = rcnav.ESN(units=50, spectral_radius=0.9, leak=0.8, bias=0.2, ridge=1e-6, seed=2).fit(U, Y, warmup=30)
    d = tmp_path / "model"
    esn.save(d)
    np.save(tmp_path / "U.npy", U)
    cli("harvest", "--W", d / "W.npy", "--Win", d / "Win.npy", "--bias", d / "bias.npy",
        "--leak", d / "leak.npy", "--u", tmp_path / "U.npy", "--out", tmp_path / "X.npy")
    X = np.load(tmp_path / "X.npy")
    assert np.max(np.abs(X - esn.run(U))) <= 1e-12
    np.save(tmp_path / "Z.npy", extended(esn.model, X, U))
    cli("predict", "--states", tmp_path / "Z.npy", "--readout", d / "Wout.npy", "--out", tmp_path / "Y.npy")
    assert np.max(np.abs(np.load(tmp_path / "Y.npy") - esn.predict(U))) <= 1e-12
    # and `rcnav train` on the same z fits the same readout as the engine's train (after warm-up)
    np.save(tmp_path / "Zw.npy", extended(esn.model, X, U)[30:, :-1])
    np.save(tmp_path / "Yw.npy", Y[30:])
    cli("train", "--states", tmp_path / "Zw.npy", "--targets", tmp_path / "Yw.npy", "--ridge", "1e-6",
        "--add-bias", "--out", tmp_path / "Wout.npy")
    W_cli = np.load(tmp_path / "Wout.npy")
    assert W_cli.shape == esn.model.Wout.shape
    rel = np.max(np.abs(W_cli - esn.model.Wout)) / np.max(np.abs(esn.model.Wout))
    assert rel <= max(1e-9, 1e-15 * esn.report["condition"])
