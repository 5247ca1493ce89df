#!/usr/bin/env python3
"""Side-by-side check of rcnav's SFA and FastICA against MDP and scikit-learn (issue 5).

Generates the same inputs for every library (seeded numpy), times each library's fit on them
in this process or through `rcnav sfa` / `rcnav ica` (whose summary line reports the fit time
without file I/O), and compares the results:
  SFA      per-output |corr| of rcnav's and MDP's slow features (both slowest first) and the
           relative difference of their Delta values;
  FastICA  each method's components against the true sources (|corr| after the best
           one-to-one matching) and rcnav's against MDP's. MDP runs twice: with its defaults
           (limit 0.001, then fine-tuning with pow3) and with rcnav's settings (limit 1e-4,
           no fine-tuning); both seeded, with their fixed-point step counts.

Needs the Debian packages python3-mdp python3-sklearn python3-numpy python3-scipy
(bash scripts/setup.sh --compare). Usage:
  python3 bench/compare/compare_mdp.py --rcnav build/release/experiments/rcnav --work /tmp/cmp
      [--rows 172800] [--features 608] [--out-dim 128] [--json results.json]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

try:
    import numpy as np
except ImportError:
    sys.exit("compare_mdp: NumPy is missing: bash scripts/setup.sh --compare installs it with "
             "MDP and scikit-learn for Debian's /usr/bin/python3")


def reservoir_like(rows, features, seed):
    """AR(1) low-pass noise per column (time constants 1..50 steps) plus 16 shared slow
    components, through tanh: the recipe of bench/bench_sfa_ica.cpp, not its exact numbers."""
    from scipy.signal import lfilter
    rng = np.random.default_rng(seed)
    X = np.empty((rows, features))
    taus = np.linspace(1.0, 50.0, features)
    for j in range(features):
        a = np.exp(-1.0 / taus[j])
        X[:, j] = lfilter([np.sqrt(1 - a * a)], [1.0, -a], rng.standard_normal(rows))
    t = np.arange(rows)
    slow = np.stack([np.sin(2 * np.pi * t / (rows / (k + 1.5)) + rng.uniform(0, 6.3)) for k in range(16)], 1)
    X += slow @ rng.standard_normal((16, features))
    return np.tanh(0.5 * X)


def ica_sources(rows, count, seed):
    """Independent non-Gaussian sources: uniform, Laplace, sparse bursts, square waves."""
    rng = np.random.default_rng(seed)
    S = np.empty((rows, count))
    t = np.arange(rows)
    for j in range(count):
        kind = j % 4
        if kind == 0:
            s = rng.uniform(-1, 1, rows)
        elif kind == 1:
            s = rng.laplace(size=rows)
        elif kind == 2:
            s = rng.standard_normal(rows) * (rng.uniform(size=rows) < 0.1)
        else:
            s = np.sign(np.sin(2 * np.pi * t / rng.uniform(20, 500) + rng.uniform(0, 6.3)))
        S[:, j] = (s - s.mean()) / s.std()
    return S


def abs_corr(A, B):
    A = (A - A.mean(0)) / A.std(0)
    B = (B - B.mean(0)) / B.std(0)
    return np.abs(A.T @ B) / A.shape[0]


def matched(A, B):
    """|corr| of the best one-to-one matching of A's columns to B's (Hungarian)."""
    from scipy.optimize import linear_sum_assignment
    C = abs_corr(A, B)
    r, c = linear_sum_assignment(-C)
    return C[r, c]


def mdp_fastica(mdp, Z, g, **settings):
    """Seeded MDP FastICA (symmetric). Returns (node, seconds, fixed-point steps); the steps are
    counted from MDP's verbose log (its node keeps only the final convergence value)."""
    import contextlib
    import io
    mdp.numx_rand.seed(0)  # MDP draws its initial guess from numpy's global generator
    node = mdp.nodes.FastICANode(approach="symm", g=g, verbose=True, **settings)
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        t0 = time.perf_counter()
        node.train(Z)
        node.stop_training()
        seconds = time.perf_counter() - t0
    return node, seconds, log.getvalue().count("Step no.")


def run_rcnav(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    m = re.search(r"fit ([0-9.]+) s", out)
    if not m:
        sys.exit("compare_mdp: no fit time in rcnav's output: " + out)
    return float(m.group(1)), out.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rcnav", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--rows", type=int, default=172800)
    ap.add_argument("--features", type=int, default=608)
    ap.add_argument("--out-dim", type=int, default=128)
    ap.add_argument("--skip-sklearn", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args()
    try:
        import mdp
        import sklearn
        from sklearn.decomposition import FastICA
    except ImportError as e:
        sys.exit(f"compare_mdp: {e}: bash scripts/setup.sh --compare installs MDP and scikit-learn "
                 "for Debian's /usr/bin/python3")
    if not os.access(a.rcnav, os.X_OK):
        sys.exit(f"compare_mdp: --rcnav {a.rcnav}: not an executable (build it first)")
    os.makedirs(a.work, exist_ok=True)
    res = {"rows": a.rows, "features": a.features, "out_dim": a.out_dim,
           "mdp": mdp.__version__, "sklearn": sklearn.__version__, "numpy": np.__version__}

    # --- SFA ---
    X = reservoir_like(a.rows, a.features, 1)
    np.save(os.path.join(a.work, "sfa_in.npy"), X)
    node = mdp.nodes.SFANode(output_dim=a.out_dim)
    t0 = time.perf_counter()
    node.train(X)
    node.stop_training()
    res["sfa_mdp_s"] = time.perf_counter() - t0
    Y_mdp = node.execute(X)
    d_mdp = np.asarray(node.d)[: a.out_dim]
    model = os.path.join(a.work, "sfa_model")
    res["sfa_rcnav_s"], res["sfa_rcnav_line"] = run_rcnav(
        [a.rcnav, "sfa", "--in", os.path.join(a.work, "sfa_in.npy"), "--out-dim", str(a.out_dim),
         "--out", os.path.join(a.work, "sfa_out.npy"), "--save-model", model])
    Y_rc = np.load(os.path.join(a.work, "sfa_out.npy"))
    d_rc = np.load(os.path.join(model, "delta.npy"))
    c = np.array([abs_corr(Y_rc[:, [j]], Y_mdp[:, [j]])[0, 0] for j in range(a.out_dim)])
    res["sfa_corr_min"], res["sfa_corr_median"] = float(c.min()), float(np.median(c))
    res["sfa_corr_first_below_0.999"] = int(np.argmax(c < 0.999)) if (c < 0.999).any() else None
    res["sfa_delta_rel_max"] = float(np.max(np.abs(d_rc - d_mdp) / np.abs(d_mdp)))
    del X, Y_mdp, Y_rc

    # --- FastICA: 128 components on a random mixture of 128 sources ---
    k = a.out_dim
    S = ica_sources(a.rows, k, 2)
    M = np.random.default_rng(3).standard_normal((k, k))
    Z = S @ M.T
    np.save(os.path.join(a.work, "ica_in.npy"), Z)
    for fun, mdp_g, sk_fun in (("pow3", "pow3", "cube"), ("gauss", "gaus", "exp")):
        # MDP's defaults (as the issue measured): stop at limit 0.001, then fine-tune with
        # fine_g = pow3 (step size 0.01) - for g = gaus that is another nonlinearity.
        node, res[f"ica_{fun}_mdp_s"], res[f"ica_{fun}_mdp_steps"] = mdp_fastica(mdp, Z, mdp_g)
        U_mdp = node.execute(Z)
        # Equal settings: rcnav's and scikit-learn's tolerance 1e-4 on the same criterion
        # (1 - min |diag(W W_old')|), no fine-tuning: one nonlinearity throughout.
        _, res[f"ica_{fun}_mdp_equal_s"], res[f"ica_{fun}_mdp_equal_steps"] = mdp_fastica(
            mdp, Z, mdp_g, fine_g=None, limit=1e-4)
        res[f"ica_{fun}_rcnav_s"], res[f"ica_{fun}_rcnav_line"] = run_rcnav(
            [a.rcnav, "ica", "--in", os.path.join(a.work, "ica_in.npy"), "--components", str(k),
             "--fun", fun, "--out", os.path.join(a.work, f"ica_{fun}.npy")])
        m = re.search(r"iterations: ([0-9]+)", res[f"ica_{fun}_rcnav_line"])
        res[f"ica_{fun}_rcnav_iterations"] = int(m.group(1)) if m else None
        for other in ("mdp", "mdp_equal"):
            res[f"ica_{fun}_speedup_vs_{other}"] = res[f"ica_{fun}_{other}_s"] / res[f"ica_{fun}_rcnav_s"]
        U_rc = np.load(os.path.join(a.work, f"ica_{fun}.npy"))
        res[f"ica_{fun}_rcnav_vs_sources_min"] = float(matched(U_rc, S).min())
        res[f"ica_{fun}_mdp_vs_sources_min"] = float(matched(U_mdp, S).min())
        res[f"ica_{fun}_rcnav_vs_mdp_min"] = float(matched(U_rc, U_mdp).min())
        if not a.skip_sklearn:
            ica = FastICA(n_components=k, algorithm="parallel", fun=sk_fun, whiten="unit-variance",
                          tol=1e-4, max_iter=1000, random_state=0)
            t0 = time.perf_counter()
            U_sk = ica.fit_transform(Z)
            res[f"ica_{fun}_sklearn_s"] = time.perf_counter() - t0
            res[f"ica_{fun}_sklearn_iterations"] = int(ica.n_iter_)
            res[f"ica_{fun}_sklearn_vs_sources_min"] = float(matched(U_sk, S).min())
            res[f"ica_{fun}_rcnav_vs_sklearn_min"] = float(matched(U_rc, U_sk).min())
            res[f"ica_{fun}_speedup_vs_sklearn"] = res[f"ica_{fun}_sklearn_s"] / res[f"ica_{fun}_rcnav_s"]

    for key, v in res.items():
        print(f"{key}: {v:.6g}" if isinstance(v, float) else f"{key}: {v}")
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(res, f, indent=1)
        os.replace(tmp, a.json)


if __name__ == "__main__":
    main()
