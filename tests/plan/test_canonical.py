"""The fast canonical JSON of plans is exactly ``json.dumps`` with sorted keys, no spaces."""

from __future__ import annotations

import hashlib
import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.api import compile_task
from paci_cli.plan.canonical import dumps, dumps_numbers, dumps_plan
from paci_cli.plan.io import content_hash, seal, write_plan
from tests.conftest import CORPUS


def _reference(data: object) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


finite = st.floats(allow_nan=False, allow_infinity=False)
# every decimal magnitude, and values rounded to 1e-9 as plans store them
magnitudes = st.builds(
    lambda m, e, r: round(m * 10.0**e, 9) if r else m * 10.0**e,
    st.floats(-10, 10, allow_nan=False),
    st.integers(-12, 18),
    st.booleans(),
)
numbers = st.one_of(finite, magnitudes, st.integers(-(2**53), 2**53))


@settings(max_examples=300, deadline=None)
@given(values=st.lists(numbers, max_size=60), rows=st.lists(st.lists(magnitudes, max_size=7)))
def test_number_arrays_read_as_python_writes_them(values, rows):
    data = {"t": values, "q": rows, "step": 0.01}
    assert dumps_numbers(data) == _reference(data)


@pytest.mark.parametrize(
    "value",
    [1e-05, 4.43e-05, 9.999999999999999e-05, 1e-4, 1e-9, 2.5e-07, 10.00001, -0.00002, 0.0, -0.0],
)
def test_the_floats_orjson_writes_otherwise(value):
    data = {"t": [value, [value], -value], "step": value}
    assert dumps_numbers(data) == _reference(data)


def test_numbers_orjson_does_not_write_fall_back_to_json():
    data = {"t": [math.inf, math.nan, 1.0], "q": [2**70, -(2**65)]}
    assert dumps_numbers(data) == _reference(data)


@pytest.fixture(scope="module")
def plan():
    return compile_task(CORPUS / "valid" / "minimal.yaml")


def test_a_plan_reads_as_json_writes_it_with_trajectories_and_candidates(plan):
    data = plan.model_dump(mode="json")
    segment = data["segments"][0]
    candidate = {"threshold": 0.5, "trajectory": segment["trajectory"], "name": "\x00 é \u2028"}
    data["segments"].append({**segment, "candidates": [candidate, {"trajectory": None}]})
    before = _reference(data)
    assert dumps_plan(data) == before == dumps(data)
    assert _reference(data) == before  # the data is not changed


def test_the_written_file_is_the_canonical_json_of_the_sealed_plan(plan, tmp_path):
    out = tmp_path / "plan.json"
    sealed = write_plan(plan, out)
    text = out.read_text()
    data = json.loads(text)
    assert text == _reference(data) + "\n"
    body = {k: v for k, v in data.items() if k != "content_sha256"}
    assert data["content_sha256"] == hashlib.sha256(_reference(body).encode()).hexdigest()
    assert data["content_sha256"] == content_hash(data) == sealed.content_sha256
    assert sealed == seal(plan)


def test_a_plan_with_candidates_takes_the_fast_path(plan, monkeypatch):
    # sorted keys put "candidates" before "trajectory": every stand-in must still be spliced
    from paci_cli.plan import canonical

    data = plan.model_dump(mode="json")
    segment = data["segments"][0]
    candidate = {"threshold": 0.5, "trajectory": segment["trajectory"]}
    data["segments"][0] = {**segment, "candidates": [candidate, dict(candidate)]}
    expected = _reference(data)
    whole = []
    real = canonical.dumps

    def spy(value):
        whole.append("trajectory" in json.dumps(value) and "\\u0000paci" not in real(value))
        return real(value)

    monkeypatch.setattr(canonical, "dumps", spy)
    assert canonical.dumps_plan(data) == expected
    assert not any(whole), "the whole plan went through json.dumps (the slow path)"
