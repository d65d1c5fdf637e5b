"""Issue 19, item 4: data reaches the library as views, and long calls run in parallel threads.

KoopmanEstimator's episodes against tables built here independently (boolean masks, as it did
before); strided numpy views against contiguous copies; threads against the serial results. The
timing target (two threads <= 0.6x serial) is tests/bench/python_threads.py, not a test.
"""
import json
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

koopctl = pytest.importorskip("koopctl", reason="the Python module is not built (no pybind11 found)")

BINARY = os.environ["KOOPCTL_BINARY"]
SOURCE = os.environ["KOOPCTL_SOURCE_DIR"]
PAPER = os.path.join(SOURCE, "problems", "paper_2dof.json")
STATES, INPUTS = ["q1", "q2", "dq1", "dq2"], ["tau1", "tau2"]
CONFIG = {"method": "edmdc", "state": STATES, "input": INPUTS,
          "dictionary": [{"type": "monomials", "degree": 2}], "regularization": {"type": "ridge", "lambda": 1e-8}}


@pytest.fixture(scope="module")
def frame(tmp_path_factory):
    d = tmp_path_factory.mktemp("threads")
    problem = os.path.join(SOURCE, "problems", "arm_collect.json")
    subprocess.run([BINARY, "collect", problem, "--set", "collect.episodes=5", "--set", "collect.samples=300",
                    "--out", str(d / "train.csv")], check=True, capture_output=True)
    return pd.read_csv(d / "train.csv", float_precision="round_trip")


def masked_tables(X, U, ids, dt):
    """The estimator's tables as it built them before: one boolean mask per episode id."""
    tables = []
    for e in dict.fromkeys(ids.tolist()):
        rows = ids == e
        table = {"t": np.arange(int(rows.sum())) * dt}
        table.update({name: X[rows, i].copy() for i, name in enumerate(STATES)})
        table.update({name: U[rows, j].copy() for j, name in enumerate(INPUTS)})
        tables.append(table)
    return tables


@pytest.mark.parametrize("scatter", [False, True])
def test_estimator_fit_is_identify_on_its_episodes(frame, scatter):
    X, U = frame[STATES].to_numpy(), frame[INPUTS].to_numpy()
    ids = frame["episode"].to_numpy()
    if scatter:  # ids in scattered runs: each id's rows are gathered in order, as before
        ids = np.array([(k // 50) % 3 for k in range(len(ids))]) * 7 - 4
    estimator = koopctl.KoopmanEstimator({k: v for k, v in CONFIG.items() if k not in ("state", "input")},
                                         dt=0.002, state=STATES, input=INPUTS).fit(X, U, episodes=ids)
    reference = koopctl.identify(masked_tables(X, U, ids, 0.002), CONFIG)
    # The same doubles in the same episodes: the same model, to the bit.
    assert np.array_equal(estimator.model_.A, reference.A)
    assert np.array_equal(estimator.model_.B, reference.B)


def test_strided_views_are_read_as_their_values(frame):
    data = np.ascontiguousarray(frame[["t"] + STATES + INPUTS + ["episode"]].to_numpy())  # each column strided
    views = {name: data[:, c] for c, name in enumerate(["t"] + STATES + INPUTS + ["episode"])}
    assert not views["q1"].flags["C_CONTIGUOUS"]
    copies = {name: np.ascontiguousarray(v) for name, v in views.items()}
    reversed_rows = {name: v[::-1][::-1] for name, v in views.items()}  # negative strides, same values
    a = koopctl.identify(views, CONFIG)
    assert np.array_equal(a.A, koopctl.identify(copies, CONFIG).A)
    assert np.array_equal(a.A, koopctl.identify(reversed_rows, CONFIG).A)
    ints = dict(copies, episode=frame["episode"].to_numpy().astype(np.int32))  # converted once
    assert np.array_equal(a.A, koopctl.identify(ints, CONFIG).A)


def test_threads_give_the_serial_results(frame):
    overrides = ["simulation.t_final=0.5"]
    data = {name: frame[name].to_numpy() for name in frame.columns}
    serial_sim = koopctl.simulate(PAPER, controllers=["pid"], overrides=overrides)
    serial_model = koopctl.identify(data, CONFIG)
    serial_val = koopctl.validate(serial_model, data, [1, 5])
    with ThreadPoolExecutor(max_workers=2) as pool:
        sims = [pool.submit(koopctl.simulate, PAPER, ["pid"], overrides) for _ in range(2)]
        models = [pool.submit(koopctl.identify, data, CONFIG) for _ in range(2)]
        vals = [pool.submit(koopctl.validate, serial_model, data, [1, 5]) for _ in range(2)]
        for s in sims:
            run, ref = s.result()["runs"][0], serial_sim["runs"][0]
            assert run["metrics"] == ref["metrics"]
            assert np.array_equal(run["data"]["q1"], ref["data"]["q1"])
        for m in models:
            assert np.array_equal(m.result().A, serial_model.A)
        for v in vals:
            assert v.result()["per_horizon"] == serial_val["per_horizon"]
    # Errors raised while the GIL is released still reach Python as InputError.
    with ThreadPoolExecutor(max_workers=2) as pool:
        bad = pool.submit(koopctl.identify, dict(data, t=data["t"][::-1].copy()), CONFIG)
        with pytest.raises(koopctl.InputError, match="does not increase"):
            bad.result()
