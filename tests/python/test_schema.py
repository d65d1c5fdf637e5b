"""`koopctl schema KIND` checked with an independent validator (Debian's python3-jsonschema,
Draft 2020-12): the committed schemas/ are the generated ones, every shipped input validates, and
the schema refuses what koopctl refuses (an unknown key, a string for a number, a made-up enum
value)."""

import copy
import json
import os
import subprocess
import tempfile
from pathlib import Path

import jsonschema
import pytest

BINARY = os.environ["KOOPCTL_BINARY"]
SOURCE = Path(os.environ["KOOPCTL_SOURCE_DIR"])
SCHEMAS = SOURCE / "schemas"

# The shipped inputs of each kind (problems/ holds problem files unless listed here).
NOT_PROBLEMS = {"arm_identify.json": "identify", "puma560_identify.json": "identify"}


def generated(kind):
    r = subprocess.run([BINARY, "schema", kind], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def validator(kind):
    schema = json.loads(generated(kind))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def collect_blocks():
    """The collect blocks of the shipped problems and of their inline KFOSMC recipes."""
    out = []
    for path in shipped("problem"):
        problem = json.loads(path.read_text())
        if "collect" in problem:
            out.append((f"{path.name}: collect", problem["collect"]))
        for name, block in problem.get("controllers", {}).items():
            if block.get("type") in ("kfosmc", "koopman_mpc") and isinstance(block.get("model"), dict):
                out.append((f"{path.name}: controllers.{name}.model.collect", block["model"]["collect"]))
    return out


def tuning_blocks():
    """The tuning blocks of the shipped problems."""
    return [(f"{p.name}: tuning", json.loads(p.read_text())["tuning"]) for p in shipped("problem")
            if "tuning" in json.loads(p.read_text())]


def shipped(kind):
    if kind == "problem":
        return [p for p in sorted((SOURCE / "problems").glob("*.json")) if p.name not in NOT_PROBLEMS]
    if kind == "model":
        return sorted((SOURCE / "problems/models").glob("*.json"))
    return [SOURCE / "problems" / name for name, k in NOT_PROBLEMS.items() if k == kind]


KINDS = sorted(p.name.removesuffix(".schema.json") for p in SCHEMAS.glob("*.schema.json"))


def test_every_kind_is_committed():
    assert "problem" in KINDS


@pytest.mark.parametrize("kind", KINDS)
def test_committed_schema_is_the_generated_one(kind):
    assert (SCHEMAS / f"{kind}.schema.json").read_text() == generated(kind), (
        f"regenerate: koopctl schema {kind} > schemas/{kind}.schema.json")


@pytest.mark.parametrize("kind", KINDS)
def test_committed_reference_is_the_generated_one(kind):
    r = subprocess.run([BINARY, "schema", kind, "--markdown"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (SCHEMAS / f"{kind}.md").read_text() == r.stdout, (
        f"regenerate: koopctl schema {kind} --markdown > schemas/{kind}.md")


def test_reference_rows_come_from_the_declarations():
    """One row of the problem reference, against the schema it is made from."""
    schema = json.loads(generated("problem"))
    plant = schema["properties"]["plant"]
    arm = next(b for b in plant["oneOf"] if b["properties"]["type"] == {"const": "two_link_arm"})
    m1 = arm["properties"]["m1"]
    row = f"| `plant{{type: two_link_arm}}.m1` | number > 0 | `{json.dumps(m1['default'])}` | {m1['description']} |"
    assert row in (SCHEMAS / "problem.md").read_text().splitlines()


@pytest.mark.parametrize("kind", KINDS)
def test_shipped_files_validate(kind):
    blocks = {"collect": collect_blocks, "tuning": tuning_blocks}
    inputs = blocks[kind]() if kind in blocks else [(p.name, json.loads(p.read_text())) for p in shipped(kind)]
    assert inputs, kind
    v = validator(kind)
    for name, value in inputs:
        errors = [e.message for e in v.iter_errors(value)]
        assert not errors, f"{name}: {errors[:3]}"


def paper():
    return json.loads((SOURCE / "problems/paper_2dof.json").read_text())


def refused_by_koopctl(problem, verb=("simulate", "--controllers", "pid")):
    """`koopctl VERB p.json ... --out out` exits 2 and writes nothing; and its stderr."""
    with tempfile.TemporaryDirectory(prefix="koopctl_schema_") as d:
        path = Path(d) / "p.json"
        path.write_text(json.dumps(problem))
        r = subprocess.run([BINARY, verb[0], path, *verb[1:], "--out", Path(d) / "out"], capture_output=True, text=True)
        return r.returncode == 2 and not (Path(d) / "out").exists(), r.stderr


def mutated(edit):
    p = copy.deepcopy(paper())
    p["simulation"]["t_final"] = 0.01  # koopctl runs it when the schema accepts it: keep it short
    edit(p)
    return p


BAD = {
    "unknown_key": lambda p: p["plant"].update({"mass1": 1}),
    "string_for_number": lambda p: p["controllers"]["pid"].update({"kp": "40"}),
    "unknown_enum_value": lambda p: p["simulation"].update({"integrator": "rk5"}),
    # in a controller that is not run: every block is read, not only the selected ones
    "nested_unknown_key": lambda p: p["controllers"]["fosmc"]["fractional"].update({"methd": "fast"}),
    "out_of_range": lambda p: p["plant"].update({"m1": -1}),
    # inside kfosmc's inline recipe: the problem schema describes collect and identify as declared
    "recipe_identify_unknown_key":
        lambda p: p["controllers"]["kfosmc"]["model"]["identify"].update({"regularisation": {"lambda": 1e-6}}),
    "recipe_collect_string_for_number":
        lambda p: p["controllers"]["kfosmc"]["model"]["collect"].update({"episodes": "40"}),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_schema_refuses_what_koopctl_refuses(case):
    v = validator("problem")
    good = mutated(lambda p: None)
    assert not list(v.iter_errors(good))
    bad = mutated(BAD[case])
    assert list(v.iter_errors(bad)), f"the schema accepts {case}"
    refused, stderr = refused_by_koopctl(bad)
    assert refused, stderr


def test_recipe_typo_is_refused_before_the_recipe_runs():
    """Simulating the kfosmc itself: refused on reading, before collecting (well under a second)."""
    bad = mutated(BAD["recipe_identify_unknown_key"])
    refused, stderr = refused_by_koopctl(bad, ("simulate", "--controllers", "kfosmc"))
    assert refused, stderr
    assert "controllers.kfosmc.model.identify" in stderr and 'did you mean "regularization"' in stderr, stderr


def tune_robust():
    p = json.loads((SOURCE / "problems/tune_robust.json").read_text())
    p["simulation"]["t_final"] = 0.01  # see mutated()
    p["tuning"]["fosmc"]["budget"] = 1
    return p


# Edits of tune_robust.json's fosmc tuning block and its scenarios, which only `tune` reads.
BAD_TUNING = {
    "unknown_key": lambda p: p["tuning"]["fosmc"].update({"budjet": 3}),
    "string_for_number": lambda p: p["tuning"]["fosmc"].update({"xtol_rel": "1e-4"}),
    "unknown_algorithm": lambda p: p["tuning"]["fosmc"].update({"algorithm": "LN_COBYLAA"}),
    "unknown_metric": lambda p: p["tuning"]["fosmc"]["constraints"][0].update({"metric": "saturation_tme"}),
    "bad_aggregate": lambda p: p["tuning"]["fosmc"].update({"aggregate": "worst"}),
    "scenario_unknown_key": lambda p: p["scenarios"].update({"list": [{"name": "nominal", "wieght": 1}]}),
    "sample_count_string": lambda p: p["scenarios"]["sample"].update({"count": "8"}),
}


@pytest.mark.parametrize("case", sorted(BAD_TUNING))
def test_tuning_schema_refuses_what_tune_refuses(case):
    problem_schema, tuning_schema = validator("problem"), validator("tuning")
    good = tune_robust()
    assert not list(problem_schema.iter_errors(good))
    assert not list(tuning_schema.iter_errors(good["tuning"]))
    bad = tune_robust()
    BAD_TUNING[case](bad)
    assert list(problem_schema.iter_errors(bad)), f"the problem schema accepts {case}"
    if bad["tuning"] != good["tuning"]:
        assert list(tuning_schema.iter_errors(bad["tuning"])), f"the tuning schema accepts {case}"
    refused, stderr = refused_by_koopctl(bad, ("tune", "--controller", "fosmc"))
    assert refused, stderr


def test_dollar_schema_key_is_accepted():
    p = mutated(lambda p: p.update({"$schema": "../schemas/problem.schema.json"}))
    assert not list(validator("problem").iter_errors(p))
    with tempfile.TemporaryDirectory(prefix="koopctl_schema_") as d:
        path = Path(d) / "p.json"
        path.write_text(json.dumps(p))
        r = subprocess.run([BINARY, "simulate", path, "--controllers", "pid", "--out", Path(d) / "out"],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr


def test_unknown_kind_is_refused():
    r = subprocess.run([BINARY, "schema", "problme"], capture_output=True, text=True)
    assert r.returncode == 2 and "did you mean \"problem\"" in r.stderr, r.stderr


# --- identification configs and model files -------------------------------------------------------

VALID = SOURCE / "tests/malformed/valid"
# Beyond problems/: the test data that koopctl accepts (the fuzz seeds also hold refused inputs).
TEST_INPUTS = {
    "identify": [VALID / "ident.json", SOURCE / "tests/fuzz/seeds/identify_config/arm.json",
                 SOURCE / "tests/fuzz/seeds/identify_config/dmd.json"],
    "model": [VALID / "model.json", SOURCE / "tests/malformed/model/valid_model.json",
              *sorted((SOURCE / "tests/fuzz/seeds/model").glob("*.json"))],
}


def recipe_identify_blocks():
    out = []
    for path in shipped("problem"):
        for name, block in json.loads(path.read_text()).get("controllers", {}).items():
            if block.get("type") in ("kfosmc", "koopman_mpc") and isinstance(block.get("model"), dict):
                out.append((f"{path.name}: controllers.{name}.model.identify", block["model"]["identify"]))
    return out


def written_model(d):
    """A model koopctl identify writes now (the schema must describe its own output)."""
    out = Path(d) / "written.json"
    r = subprocess.run([BINARY, "identify", VALID / "data.csv", "--config", VALID / "ident.json", "--out", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())


@pytest.mark.parametrize("kind", ["identify", "model"])
def test_test_data_validates(kind):
    inputs = [(str(p.relative_to(SOURCE)), json.loads(p.read_text())) for p in TEST_INPUTS[kind]]
    with tempfile.TemporaryDirectory(prefix="koopctl_schema_") as d:
        inputs += recipe_identify_blocks() if kind == "identify" else [("written model", written_model(d))]
    assert len(inputs) >= 3
    v = validator(kind)
    for name, value in inputs:
        errors = [e.message for e in v.iter_errors(value)]
        assert not errors, f"{name}: {errors[:3]}"


def refused_by(kind, value):
    """koopctl identify (a config) or validate (a model) exits 2 on `value` and writes nothing."""
    with tempfile.TemporaryDirectory(prefix="koopctl_schema_") as d:
        path, out = Path(d) / "in.json", Path(d) / "out.json"
        path.write_text(json.dumps(value))
        args = (["identify", VALID / "data.csv", "--config", path] if kind == "identify"
                else ["validate", path, VALID / "data.csv"])
        r = subprocess.run([BINARY, *args, "--out", out], capture_output=True, text=True)
        return r.returncode == 2 and not out.exists(), r.stderr


BAD_IDENTIFY = {
    "unknown_key": lambda c: c.update({"regularisation": {"lambda": 1}}),
    "nested_unknown_key": lambda c: c["dictionary"][1].update({"off": ["q1"]}),
    "string_for_number": lambda c: c.update({"regularization": {"lambda": "1e-6"}}),
    "method_typo": lambda c: c.update({"method": "edmdd"}),
    "dictionary_type_typo": lambda c: c["dictionary"][1].update({"type": "trigg"}),
    "out_of_range": lambda c: c["dictionary"].append({"type": "monomials", "degree": 0}),
}

BAD_MODEL = {
    "unknown_key": lambda m: m.update({"extra": 1}),
    "string_for_number": lambda m: m.update({"dt": "0.002"}),
    "matrix_entry_string": lambda m: m["A"][0].__setitem__(0, "x"),
    "method_typo": lambda m: m.update({"method": "edmdd"}),
    "dictionary_type_typo": lambda m: m["dictionary"]["items"][0].update({"type": "identiy"}),
}


BAD_INPUTS = {"identify": (VALID / "ident.json", BAD_IDENTIFY), "model": (VALID / "model.json", BAD_MODEL)}


@pytest.mark.parametrize("kind,case", [(k, c) for k, (_, cases) in BAD_INPUTS.items() for c in sorted(cases)])
def test_identify_and_model_schemas_refuse_what_koopctl_refuses(kind, case):
    v = validator(kind)
    path, cases = BAD_INPUTS[kind]
    good = json.loads(path.read_text())
    assert not list(v.iter_errors(good))
    bad = copy.deepcopy(good)
    cases[case](bad)
    assert list(v.iter_errors(bad)), f"the schema accepts {case}"
    refused, stderr = refused_by(kind, bad)
    assert refused, stderr
