"""koopctl's CSVs and identification checked with independent Python tools (Debian's
python3-pandas and python3-numpy): the files load with library defaults, and the solve of the
recommended config predicts as numpy.linalg.lstsq's solve (its COD, asked for, matches lstsq)."""

import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

BINARY = os.environ["KOOPCTL_BINARY"]
SOURCE = Path(os.environ["KOOPCTL_SOURCE_DIR"])


def koopctl(*args):
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


@pytest.fixture(scope="module")
def work():
    with tempfile.TemporaryDirectory(prefix="koopctl_py_") as d:
        d = Path(d)
        # README's typical identification: the shipped collect problem (40 episodes x 1000
        # samples) for training, 10 episodes of another seed held out.
        collect = [SOURCE / "problems/arm_collect.json"]
        koopctl("collect", *collect, "--out", d / "train.csv")
        koopctl("collect", *collect, "--set", "collect.seed=2", "--set", "collect.episodes=10",
                "--out", d / "test.csv")
        yield d


def test_collected_csv_loads_with_pandas_and_numpy_defaults(work):
    frame = pd.read_csv(work / "train.csv")
    assert list(frame.columns) == ["t", "q1", "q2", "dq1", "dq2", "tau1", "tau2", "episode"]
    assert len(frame) == 40 * 1000
    assert frame["episode"].nunique() == 40
    table = np.genfromtxt(work / "train.csv", delimiter=",", names=True)
    assert table.dtype.names == tuple(frame.columns)
    assert table.shape == (40 * 1000,)
    assert np.all(np.isfinite(table["dq1"]))
    # Same numbers through both readers: genfromtxt parses the shortest round-trip decimals
    # exactly; pandas' default (fast, not round-trip) parser is off by a few ulp, hence 1e-12.
    np.testing.assert_allclose(table["tau2"], frame["tau2"].to_numpy(), rtol=1e-12, atol=0)
    exact = pd.read_csv(work / "train.csv", float_precision="round_trip")
    np.testing.assert_array_equal(table["tau2"], exact["tau2"].to_numpy())
    sidecar = json.loads((work / "train.csv.json").read_text())
    for key in ("seed", "episodes", "samples", "sample_time", "koopctl_version", "command"):
        assert key in sidecar, key
    assert sidecar["seed"] == 1 and sidecar["episodes"] == 40 and sidecar["sample_time"] == 0.002
    assert "collect" in sidecar["command"]


def lifted_pairs(path, p):
    """Θ (pairs x regressors) and Y (pairs x p) from the lifted CSV: consecutive rows of one episode."""
    lifted = pd.read_csv(path)
    thetas, targets = [], []
    for _, rows in lifted.groupby("episode", sort=True):
        m = rows.drop(columns="episode").to_numpy()
        thetas.append(m[:-1])
        targets.append(m[1:, :p])
    return np.vstack(thetas), np.vstack(targets)


def test_recommended_config_matches_numpy_lstsq_and_beats_truncated_svd(work):
    config = SOURCE / "problems/arm_identify.json"
    koopctl("identify", work / "train.csv", "--config", config, "--out", work / "model.json",
            "--lifted", work / "lifted.csv", "--quiet")
    model = json.loads((work / "model.json").read_text())
    # auto solves the normal equations (LDLT); the COD of the stacked Θ, asked for, is the solve
    # whose coefficients match lstsq. Both must predict alike (issue 19: held-out nrmse to 1e-5).
    assert model["fit"]["factorization"] == "ldlt", model["fit"].get("factorization_reason")
    cod_config = json.loads(config.read_text())
    cod_config["closed_form"] = {"factorization": "cod"}
    (work / "cod_config.json").write_text(json.dumps(cod_config))
    koopctl("identify", work / "train.csv", "--config", work / "cod_config.json", "--out", work / "cod_model.json",
            "--quiet")
    cod_model = json.loads((work / "cod_model.json").read_text())
    A, B = np.array(cod_model["A"]), np.array(cod_model["B"])
    p = A.shape[0]
    theta, y = lifted_pairs(work / "lifted.csv", p)
    n, r = theta.shape
    assert n == model["fit"]["snapshots"] and r == model["fit"]["regressors"]
    lam = model["fit"]["lambda"]
    # The per-sample ridge problem as one plain least-squares system: [Θ/√N; √λ I] W = [Y/√N; 0].
    big = np.vstack([theta / np.sqrt(n), np.sqrt(lam) * np.eye(r)])
    rhs = np.vstack([y / np.sqrt(n), np.zeros((r, p))])
    w_np = np.linalg.lstsq(big, rhs, rcond=None)[0]
    w = np.hstack([A, B]).T
    err = np.abs(w - w_np).max() / np.abs(w_np).max()
    print(f"max |W - W_lstsq| / max |W_lstsq| = {err:.2e}, rank {model['fit']['rank']}, "
          f"effective {model['fit']['effective_rank']}, factorization {model['fit'].get('factorization')}")
    # The bar. Both are backward-stable solves of the same system, whose condition number
    # (σ_max(Θ/√N)/√λ ~ 7e7 at λ = 3e-11) bounds their difference by about 1e-8; measured 4e-9.
    assert err < 1e-8

    # The same lift solved by truncated-SVD least squares (numpy's default cutoff ε max(N, R)),
    # written as a model and validated by koopctl on held-out episodes.
    w_svd = np.linalg.lstsq(theta, y, rcond=None)[0]
    svd_model = dict(model)
    svd_model["A"] = w_svd[:p].T.tolist()
    svd_model["B"] = w_svd[p:].T.tolist()
    svd_model.pop("generator", None)
    svd_model.pop("generator_reason", None)
    svd_model["eigenvalues"] = []
    (work / "svd_model.json").write_text(json.dumps(svd_model))
    nrmse = {}
    for name in ("model", "cod_model", "svd_model"):
        for h in (1, 10):
            koopctl("validate", work / f"{name}.json", work / "test.csv", "--horizon", h,
                    "--out", work / f"{name}_{h}.json")
            nrmse[name, h] = np.array(json.loads((work / f"{name}_{h}.json").read_text())["nrmse"])
    for h in (1, 10):
        rec, cod, svd = nrmse["model", h].mean(), nrmse["cod_model", h].mean(), nrmse["svd_model", h].mean()
        print(f"horizon {h}: mean held-out nrmse recommended {rec:.4g}, cod {cod:.4g}, truncated SVD {svd:.4g}")
        # Measured 1e-9 (LDLT against COD, numpy's Cholesky gives the same): the bar is 1e-5.
        assert abs(rec - cod) <= 1e-5 * cod
        # Measured on this data: 0.99995 (horizon 1) and 0.9986 (horizon 10) of the SVD's.
        assert rec <= svd
