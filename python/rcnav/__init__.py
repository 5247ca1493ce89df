"""rcnav: reservoir computing (echo state networks) over rcnav's C++ engine.

A scikit-learn / ReservoirPy style layer over the pybind11 module ``rcnav._core``
(docs/python.md). Arrays are float64 with time along rows: shape (T, n), or (T,) for one
column; a list of such arrays is a list of separate sequences.

    esn = rcnav.ESN(units=300, spectral_radius=0.9, leak=0.5, ridge=1e-6, seed=1)
    esn.fit(U_train, Y_train, warmup=100)
    Y_hat = esn.predict(U_test)        # (T, n_outputs)
    X = esn.run(U_test)                # reservoir states (T, units)
    esn.save("models/mg")              # a model folder, as the C++ engine writes it
    model = rcnav.Model.load("models/mg")

Errors: bad input raises ValueError with the C++ one-line message (the field and the value),
file errors OSError, singular least-squares problems rcnav.NumericalError.
"""
import os as _os

# OpenMP waits (kernels/include/rcnav/kernels/threading.hpp): libgomp's default spin (300,000
# spins) made 2 threads 3-5x slower than 1 on a loaded machine. rcnav's executables start with
# GOMP_SPINCOUNT=1000 (kDefaultOmpSpinCount); libgomp reads it once, when it is loaded, so the
# package sets it here, before _core loads libgomp, unless the user chose a wait policy
# (OMP_WAIT_POLICY, GOMP_SPINCOUNT) or RCNAV_OMP_WAIT=keep. No effect if libgomp was already
# loaded by another module.
if not any(v in _os.environ for v in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")) and \
        _os.environ.get("RCNAV_OMP_WAIT") != "keep":
    _os.environ["GOMP_SPINCOUNT"] = "1000"

import numpy as _np

from . import _core
from ._core import datasets
from ._core import (FastIcaModel, Model, NumericalError, SfaModel, Spec, TrainReport, fastica, ridge, sfa,
                    set_thread_count, thread_count)

__version__ = _core.__version__
__all__ = ["ESN", "Model", "Spec", "TrainReport", "NumericalError", "harvest", "predict", "ridge", "sfa",
           "fastica", "SfaModel", "FastIcaModel", "spec", "set_thread_count", "thread_count", "datasets", "__version__"]


# --- helpers ---

def _toml_value(name, value):
    """A Python value as the TOML value text that Spec.set (engine set_field) reads."""
    if isinstance(value, (bool, _np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, _np.integer)):
        return str(int(value))
    if isinstance(value, (float, _np.floating)):
        return repr(float(value))
    if isinstance(value, str):
        return value
    if name == "pools":
        items = []
        for pool in value:
            items.append("{" + ", ".join(f"{k} = {_toml_value(k, v)}" for k, v in dict(pool).items()) + "}")
        return "[" + ", ".join(items) + "]"
    raise ValueError(f"{name}: {value!r} is not a number, bool or string")


def _matrix(x, name):
    a = _np.asarray(x, dtype=_np.float64)
    if a.ndim == 1:
        a = a.reshape(-1, 1)
    if a.ndim != 2:
        raise ValueError(f"{name}: a {a.ndim}-D array of shape {a.shape}; need (T, n) or (T,) with time along rows")
    return a


def _sequences(x, name):
    """(list of 2-D arrays, whether a single array was given)."""
    if isinstance(x, (list, tuple)):
        if len(x) == 0:
            raise ValueError(f"{name}: an empty list of sequences")
        return [_matrix(a, f"{name}[{i}]") for i, a in enumerate(x)], False
    return [_matrix(x, name)], True


def _one_or_list(results, single):
    return results[0] if single else list(results)


def spec(**fields):
    """A Spec (rcnav::engine::ReservoirSpec) with the given fields set, validated.

    Field names are the engine's (docs/engine.md): size, spectral_radius, leak, input_scaling,
    reservoir_fraction, bias, feedback, ridge, warmup, seed, ...; values are Python numbers,
    bools and strings (pools: a list of dicts). Unknown fields and bad values raise ValueError.
    """
    s = Spec()
    for name, value in fields.items():
        s.set(name, _toml_value(name, value))
    s.validate()
    return s


# --- functions on a Model (rcnav::engine::Esn) ---

def harvest(model, U, teacher=None, extended=False):
    """Reservoir states from x = 0 (engine harvest): (T, n_r), or z = (x, u, y_prev, 1) when
    extended. A model with output feedback needs `teacher` (teacher forcing: row t - 1 is fed
    back at step t). U may be None for a model without inputs (then teacher gives T)."""
    if U is None:
        if teacher is None:
            raise ValueError("U: None needs a teacher (it gives the number of steps)")
        teachers, single = _sequences(teacher, "teacher")
        inputs = [_np.zeros((t.shape[0], 0)) for t in teachers]
    else:
        inputs, single = _sequences(U, "U")
        teachers = [] if teacher is None else _sequences(teacher, "teacher")[0]
    return _one_or_list(model._harvest(inputs, teachers, extended), single)


def predict(model, U, steps=None):
    """Outputs of a trained model over U (engine run: outputs fed back when the model has
    feedback). U may be None for a model without inputs; then `steps` gives the length."""
    if U is None:
        if steps is None:
            raise ValueError("U: None needs steps")
        return model._run([_np.zeros((int(steps), 0))], int(steps))[0]
    inputs, single = _sequences(U, "U")
    return _one_or_list(model._run(inputs, -1), single)


def _generate(model, steps, prime=None, inputs=None, prime_inputs=None):
    """Free run with output feedback (grc.hpp): the fed-back outputs are first teacher-forced
    with `prime` (rows 0..T0-1 of the signal), then the network runs `steps` steps on its own
    outputs. Returns (steps, n_o): its predictions of rows T0 .. T0 + steps - 1."""
    n_o = model.outputs
    p = _np.zeros((0, n_o)) if prime is None else _matrix(prime, "prime")
    pu = _np.zeros((0, 0)) if prime_inputs is None else _matrix(prime_inputs, "prime_inputs")
    u = _np.zeros((0, 0)) if inputs is None else _matrix(inputs, "inputs")
    return model._generate(int(steps), p, pu, u)


def _train(model, U, Y):
    targets, _ = _sequences(Y, "Y")
    if U is None:
        inputs = [_np.zeros((t.shape[0], 0)) for t in targets]
    else:
        inputs, _ = _sequences(U, "U")
    return model._train(inputs, targets)


Model.harvest = harvest
Model.predict = predict
Model.generate = _generate
Model.train = _train
Model.__repr__ = lambda m: (f"rcnav.Model(size={m.size}, inputs={m.inputs}, outputs={m.outputs}, "
                            f"feedback={m.has_feedback}, trained={m.trained})")


# --- the estimator ---

class ESN:
    """An echo state network in scikit-learn / ReservoirPy style over rcnav::engine::Esn.

    Every argument left as None takes the C++ engine's ReservoirSpec default (docs/engine.md,
    read from the library at run time; ESN.defaults() lists them): units 400, spectral_radius
    0.99, leak 1.0 (no leak), input_scaling 0.2, density 1.0 (full W), input_density 0.3,
    no bias, ridge 1e-6, seed 1, warmup 100, no feedback.

    units            n_r (spec field `size`)
    spectral_radius  rho(W) after rescaling
    leak             leak rate alpha in (0, 1] (leak_form "after": x = (1-a) x + a tanh(...))
    input_scaling    v_i: nonzero Win entries are N(0, 1) * input_scaling
    density          fraction of nonzero W entries (`reservoir_fraction`)
    input_density    fraction of nonzero Win entries (`input_fraction`)
    bias             False/0: none; True: on with the engine's bias_scaling; a number > 0: on,
                     with that scaling (bias_fraction of the units get one)
    ridge            lambda of the ridge readout (the bias column is not penalised)
    seed             base seed of every random weight (same seed, same model, bit for bit)
    feedback         output feedback Wfb (teacher-forced in fit; needed by generate)
    warmup           rows dropped per sequence before the readout is fitted
    **fields         any other ReservoirSpec field by its engine name (leak_form, pools,
                     distribution, noise_variance, readout_input, output_function, ...)
    """

    _ALIASES = {"units": "size", "density": "reservoir_fraction", "input_density": "input_fraction"}

    def __init__(self, units=None, spectral_radius=None, leak=None, input_scaling=None, density=None,
                 bias=None, ridge=None, seed=None, feedback=None, warmup=None, input_density=None, **fields):
        given = dict(units=units, spectral_radius=spectral_radius, leak=leak, input_scaling=input_scaling,
                     density=density, input_density=input_density, ridge=ridge, seed=seed,
                     feedback=feedback, warmup=warmup)
        self._fields = {self._ALIASES.get(k, k): v for k, v in given.items() if v is not None}
        if bias is not None:
            if isinstance(bias, (bool, _np.bool_)):
                self._fields["bias"] = bool(bias)
            else:
                b = float(bias)
                if not b >= 0.0:
                    raise ValueError(f"bias: {bias!r} must be a bool or a scaling >= 0")
                self._fields["bias"] = b > 0.0
                if b > 0.0:
                    self._fields["bias_scaling"] = b
        self._fields.update(fields)
        self.spec = spec(**self._fields)  # validates now: bad values raise ValueError here
        self.model = None
        self.report = None

    @staticmethod
    def defaults():
        """The engine's ReservoirSpec defaults, {field: TOML value text}."""
        s = Spec()
        return {name: s.get(name) for name in Spec.fields()}

    def get_params(self):
        """Every spec field of this ESN, {field: TOML value text}."""
        return {name: self.spec.get(name) for name in Spec.fields()}

    @classmethod
    def from_model(cls, model):
        """An ESN around an existing rcnav.Model (e.g. Model.load of a C++-written folder)."""
        esn = cls.__new__(cls)
        esn._fields, esn.spec, esn.model, esn.report = {}, model.spec, model, None
        return esn

    @classmethod
    def load(cls, folder):
        return cls.from_model(Model.load(folder))

    def save(self, folder):
        self._model().save(folder)

    def _model(self):
        if self.model is None:
            raise ValueError("model: the ESN is not fitted; call fit(U, Y) first")
        return self.model

    def fit(self, U, Y, warmup=None):
        """Draws the reservoir (spec.seed) for U's and Y's widths and fits the ridge readout.

        U: (T, n_i), (T,), a list of sequences, or None (no inputs, e.g. a generator with
        feedback=True); Y: the targets, row t = desired output after input row t. `warmup`
        rows per sequence are dropped (default: the spec's `warmup`). Returns self; the
        training report (samples, train_nmse, ridge, solver, condition) is self.report.
        """
        targets, _ = _sequences(Y, "Y")
        if U is None:
            inputs = [_np.zeros((t.shape[0], 0)) for t in targets]
        else:
            inputs, _ = _sequences(U, "U")
        s = self.spec
        if warmup is not None:
            s = Spec.from_toml(self.spec.to_toml())
            s.set("warmup", _toml_value("warmup", warmup))
            s.validate()
        widths = {a.shape[1] for a in inputs}
        outputs = {a.shape[1] for a in targets}
        if len(widths) != 1:
            raise ValueError(f"U: sequences of different widths {sorted(widths)}")
        if len(outputs) != 1:
            raise ValueError(f"Y: sequences of different widths {sorted(outputs)}")
        model = Model.from_spec(s, widths.pop(), outputs.pop())
        self.report = model._train(inputs, targets).as_dict()
        self.model = model
        return self

    def predict(self, U=None, steps=None):
        """Outputs (T, n_o) over U (a model with feedback runs free: its own outputs fed back)."""
        return predict(self._model(), U, steps)

    def run(self, U, teacher=None):
        """Reservoir states (T, units) over U from x = 0 (teacher-forced when teacher given)."""
        return harvest(self._model(), U, teacher)

    def generate(self, steps, prime=None, inputs=None, prime_inputs=None):
        """Free run with output feedback (needs feedback=True): teacher-forced over `prime`
        (the signal's first T0 rows), then `steps` steps on its own outputs. Returns
        (steps, n_o): the predicted rows T0 .. T0 + steps - 1 of the signal."""
        return _generate(self._model(), steps, prime, inputs, prime_inputs)

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields.items())
        return f"rcnav.ESN({args})"
