"""koopctl from Python: simulate the two-link arm, identify Koopman models, validate them.

The functions mirror the CLI verbs (``koopctl simulate``, ``identify``, ``validate``) over dicts
and numpy arrays. Every computation is koopctl's C++ library; this package only converts
arguments and results. Bad input raises :class:`InputError` (a ``ValueError``) with the CLI's
one-line message; a run that cannot complete raises :class:`RunError`.

Data arguments (``data``) take any of:

- a path to a trajectory CSV or a MATLAB ``.mat`` file (see README, "Trajectory CSV");
- a dict of column name -> 1-D array (``t``, the state and input columns, optional ``episode``);
- a list of such paths or dicts (one per file or episode).
"""

from ._koopctl import InputError, Model, RunError, __version__
from . import _koopctl

__all__ = ["InputError", "RunError", "Model", "simulate", "identify", "validate", "tune", "load_model",
           "KoopmanEstimator", "__version__"]


def simulate(problem, controllers=None, overrides=None):
    """Simulate a problem's controllers, as ``koopctl simulate PROBLEM --out DIR`` (nothing written).

    problem: a path to a problem file (JSON) or the problem as a dict (its relative paths then
        resolve from the current directory).
    controllers: names of the controllers to run, in that order (default: all).
    overrides: ``"path=value"`` strings, as ``--set`` (the value parsed as JSON).

    Returns the content of report.json: ``problem``, ``runs`` (name, status, t_end, metrics,
    ...), and for each run also ``data``: column name -> numpy array of its trajectory CSV
    (t, q1..qN, dq1..dqN, tau1..tauN, q1_ref..qN_ref and the controller's signals).
    A diverged run is a result (status ``diverged``), not an error.
    """
    return _koopctl.simulate(problem, list(controllers or []), list(overrides or []))


def identify(data, config):
    """Fit a Koopman model, as ``koopctl identify DATA... --config IDENT.json``.

    data: trajectories (see the module's docstring): paths, a dict of columns, or a list.
    config: an identification config (dict, or a path to its JSON file): ``method`` (dmd, edmd,
        edmdc), ``state``, ``input``, ``dictionary`` (identity, monomials, hermite, rbf, trig,
        delay, input_product, ...), ``regularization``, ``solver`` (closed_form or ceres).
        ``koopctl schema identify`` prints every key.

    Returns a :class:`Model`.
    """
    return _koopctl.identify(data, config)


def validate(model, data, horizons=(1,)):
    """N-step prediction errors of a model, as ``koopctl validate MODEL DATA --horizon N``.

    For every window start k and horizon N: lift x_k once, roll the model forward with the
    recorded inputs, compare to x_{k+N}. Returns the validate report's content: ``horizon``,
    ``names``, ``rmse``, ``nrmse`` (per state) and ``windows`` of the first horizon, and
    ``per_horizon``: one such entry for every horizon, in the order given.
    """
    if isinstance(horizons, int):
        horizons = [horizons]
    return _koopctl.validate(model, data, list(horizons))


def tune(problem, controller, budget=None, seed=None, overrides=None, threads=None):
    """Tune a controller's gains with NLopt, as ``koopctl tune PROBLEM --controller NAME``.

    problem: a path to a problem file with a ``tuning`` block for ``controller`` (its parameters,
        bounds, algorithm or chain, constraints, aggregate over scenarios; see README "Tuning").
    budget, seed: replace ``tuning.budget`` and ``tuning.seed`` (``--budget``, ``--seed``).
    overrides: ``"path=value"`` strings, as ``--set``. threads: as ``--threads`` (default: the
        core count; the result is the same for every count).

    Returns the content of tune.json (status, feasible, constraints, initial, best, history,
    scenarios, timing) and ``tuned_problem``: the problem with the best gains, as
    tuned_problem.json. An infeasible best point is a result (status ``INFEASIBLE``).
    """
    return _koopctl.tune(problem, controller, budget, seed, list(overrides or []), threads)


def load_model(path):
    """Load a model file written by ``koopctl identify`` or :meth:`Model.save`."""
    return _koopctl.load_model(str(path))


Model.__doc__ = """A Koopman model z+ = A z + B phi(x, u), x = C z (see koopman/model.hpp).

Attributes: ``A``, ``B``, ``C`` (numpy), ``dt``, ``method``, ``state_names``, ``input_names``,
``lifted_names``, ``delay``, ``eigenvalues`` (complex numpy), ``fit`` (the fit's diagnostics).
Methods: ``lift(X)`` (rows of X are states; returns lifted rows), ``predict(x0, U)`` (the open-loop
rollout ``validate`` scores: row j is x_{j+1} under inputs U[0..j]), ``save(path)`` (atomic),
``to_dict()`` (the model JSON).
"""


class KoopmanEstimator:
    """A scikit-learn style estimator over :func:`identify` (scikit-learn itself is optional).

    ``KoopmanEstimator(config, dt=1.0, score_horizon=1, **keys)``: ``config`` is an identification
    config dict; each of its top-level keys (``regularization``, ``dictionary``, ...) is also an
    estimator parameter, so ``GridSearchCV(KoopmanEstimator(cfg), {"regularization": [...]})``
    searches it. Keyword arguments replace keys of ``config``.

    ``fit(X, U, episodes=None)``: rows of X are states and rows of U inputs, sampled every ``dt``;
    ``episodes`` (one integer per row) keeps snapshot pairs inside each episode. With
    scikit-learn's splitters use group splitters (``LeaveOneGroupOut``, ``GroupKFold``) on the
    episodes, so that no fold cuts an episode; ``score`` treats its rows as one episode.
    ``predict(X, U)``: one-step predictions (row k: x_{k+1}). ``score(X, U)``: minus the mean
    nrmse at ``score_horizon`` steps (greater is better, as scikit-learn expects).
    """

    def __init__(self, config=None, dt=1.0, score_horizon=1, **keys):
        self.config = config if config is not None else {}
        self.dt = dt
        self.score_horizon = score_horizon
        self._keys = dict(keys)

    def get_params(self, deep=True):
        params = {"config": self.config, "dt": self.dt, "score_horizon": self.score_horizon}
        for key in self.config:
            params[key] = self.config[key]
        params.update(self._keys)
        return params

    def set_params(self, **params):
        for key, value in params.items():
            if key in ("config", "dt", "score_horizon"):
                setattr(self, key, value)
            else:
                self._keys[key] = value
        return self

    def _effective_config(self, n_states, n_inputs):
        config = dict(self.config)
        config.update(self._keys)
        config.setdefault("state", ["x%d" % i for i in range(n_states)])
        if config.get("method", "edmdc") != "edmd":
            config.setdefault("input", ["u%d" % i for i in range(n_inputs)])
        return config

    def _tables(self, X, U, episodes, config):
        # The columns are views of X and U (koopctl reads strided arrays in place). Episodes that
        # are each one run of rows go as one table with an episode column, as koopctl.identify
        # takes them (the reader splits the runs); an id whose rows are scattered over several
        # runs is one episode of those rows in order, gathered once, one table per id in order
        # of first appearance.
        import numpy as np
        X = np.asarray(X, dtype=float)
        U = np.zeros((X.shape[0], 0)) if U is None else np.asarray(U, dtype=float).reshape(X.shape[0], -1)

        def table(xs, us, ids=None):
            t = {"t": np.arange(xs.shape[0]) * float(self.dt)}
            for i, name in enumerate(config["state"]):
                t[name] = xs[:, i]
            for j, name in enumerate(config.get("input", [])):
                t[name] = us[:, j]
            if ids is not None:
                t["episode"] = ids
            return t

        if episodes is None:
            return [table(X, U)]
        ids = np.asarray(episodes).reshape(-1)
        values, first, counts = np.unique(ids, return_index=True, return_counts=True)
        runs = 1 + int(np.count_nonzero(ids[1:] != ids[:-1])) if ids.size else 0
        if runs == len(values) and np.issubdtype(ids.dtype, np.integer):
            return [table(X, U, ids)]
        order = np.argsort(ids, kind="stable")  # the rows of each id, in order
        ends = np.cumsum(counts)
        return [table(X[rows], U[rows]) for rows in (order[ends[i] - counts[i]:ends[i]] for i in np.argsort(first))]

    def fit(self, X, U=None, episodes=None):
        import numpy as np
        X = np.asarray(X, dtype=float)
        n_inputs = 0 if U is None else np.asarray(U).reshape(X.shape[0], -1).shape[1]
        config = self._effective_config(X.shape[1], n_inputs)
        self.model_ = identify(self._tables(X, U, episodes, config), config)
        self.config_ = config
        return self

    def predict(self, X, U=None):
        import numpy as np
        X = np.asarray(X, dtype=float)
        U = np.zeros((X.shape[0], 0)) if U is None else np.asarray(U, dtype=float).reshape(X.shape[0], -1)
        return np.vstack([self.model_.predict(X[k], U[k:k + 1]) for k in range(X.shape[0])])

    def score(self, X, U=None, episodes=None):
        import numpy as np
        tables = self._tables(X, U, episodes, self.config_)
        result = validate(self.model_, tables, [int(self.score_horizon)])
        return -float(np.mean(result["nrmse"]))
