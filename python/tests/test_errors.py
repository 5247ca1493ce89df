"""Bad input raises ValueError with the C++ engine's one-line message."""
import numpy as np
import pytest

import rcnav


def message(excinfo):
    text = str(excinfo.value)
    assert "\n" not in text
    return text


@pytest.fixture(scope="module")
def esn():
    t = np.arange(200)
    return rcnav.ESN(units=20, seed=1).fit(np.sin(0.1 * t), np.sin(0.1 * (t + 1)), warmup=10)


def test_spec_values_and_names():
    with pytest.raises(ValueError) as e:
        rcnav.ESN(spectral_radius=-1)
    assert message(e) == "spectral_radius: -1 must be finite and >= 0"
    with pytest.raises(ValueError) as e:
        rcnav.ESN(leak=1.5)
    assert message(e).startswith("leak: 1.5")
    with pytest.raises(ValueError) as e:
        rcnav.ESN(no_such_field=1)
    assert message(e) == "unknown reservoir field 'no_such_field'"


def test_data_shapes_and_values(esn):
    with pytest.raises(ValueError) as e:
        esn.predict(np.zeros((10, 3)))
    assert message(e) == "inputs[0]: 3 columns, the model has 1 inputs"
    with pytest.raises(ValueError) as e:
        esn.predict(np.full((10, 1), np.nan))
    assert message(e) == "inputs[0]: contains NaN or Inf"
    with pytest.raises(ValueError) as e:
        esn.predict(np.zeros((2, 3, 4)))
    assert message(e).startswith("U: a 3-D array of shape (2, 3, 4)")
    with pytest.raises(ValueError) as e:
        rcnav.ridge(np.zeros((10, 3)), np.zeros((9, 1)), 1e-3)
    assert message(e) == "Y: 9 rows (time steps), X has 10"
    with pytest.raises(ValueError) as e:
        rcnav.ridge(np.ones((10, 3)), np.ones((10, 1)), -1.0)
    assert message(e) == "RidgeOptions: lambda = -1 must be finite and >= 0"


def test_generate_needs_feedback_and_numerical_errors(esn):
    with pytest.raises(ValueError) as e:
        esn.generate(10)
    assert message(e) == "generate: the model has no output feedback; build it with feedback = true"
    with pytest.raises(rcnav.NumericalError) as e:
        rcnav.ridge(np.ones((10, 3)), np.zeros((10, 1)), 0.0)
    assert "column 2 depends on the ones before it" in message(e)
    assert isinstance(e.value, ArithmeticError)
    with pytest.raises(ValueError) as e:
        rcnav.ESN().predict(np.zeros((5, 1)))
    assert message(e) == "model: the ESN is not fitted; call fit(U, Y) first"


def test_untrained_model_and_wrong_prime():
    m = rcnav.Model.from_spec(rcnav.spec(size=10, feedback=True), 0, 1)
    with pytest.raises(ValueError) as e:
        m.Wout
    assert message(e) == "readout: the model is not trained"
    with pytest.raises(ValueError) as e:
        m.generate(5)
    assert message(e) == "generate: the model is not trained"
    t = np.arange(100)
    esn = rcnav.ESN(units=10, feedback=True, seed=1).fit(None, np.sin(0.2 * t), warmup=10)
    with pytest.raises(ValueError) as e:
        esn.generate(5, prime=np.zeros((4, 2)))
    assert message(e) == "prime: 2 columns, the model has 1 outputs"
