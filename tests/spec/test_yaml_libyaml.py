"""libyaml composes what the pure-Python loader composes: the same data, marks and errors."""

from __future__ import annotations

import pytest

from paci_cli.formats import yaml_loader
from paci_cli.formats.yaml_loader import LocDict, LocList, YamlLoadError, parse_yaml_text
from tests.conftest import CORPUS, EXAMPLES, ROOT

pytestmark = pytest.mark.skipif(not yaml_loader._LIBYAML, reason="PyYAML without libyaml")

FILES = sorted(
    {*EXAMPLES.rglob("*.yaml"), *CORPUS.rglob("*.yaml"), *(ROOT / "paci_cli").rglob("*.yaml")}
)


def _shape(value):
    """Data with every position it remembers, for comparison."""
    if isinstance(value, LocDict):
        return (
            "map",
            value.mark,
            [(k, value.key_marks[k], value.value_marks[k], _shape(v)) for k, v in value.items()],
        )
    if isinstance(value, LocList):
        return ("seq", value.mark, value.item_marks, [_shape(v) for v in value])
    return (type(value).__name__, value)


def _parse(text, monkeypatch, libyaml):
    monkeypatch.setattr(yaml_loader, "_LIBYAML", libyaml)
    try:
        return _shape(parse_yaml_text(text, "f.yaml"))
    except YamlLoadError as exc:
        return [d.format_text() for d in exc.diagnostics]


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_shipped_file_loads_the_same_with_libyaml(path, monkeypatch):
    text = path.read_text(encoding="utf-8")
    assert _parse(text, monkeypatch, True) == _parse(text, monkeypatch, False)


@pytest.mark.parametrize(
    "text",
    [
        "a: 1\nb: [1, 2\n",  # unclosed flow sequence
        "a: 1\n\tb: 2\n",  # a tab as indentation
        "a: 1\n---\nb: 2\n",  # two documents
        "a: *nowhere\n",  # an undefined alias
        "a: 'x\n",  # an unclosed quote
        "[" * 2000 + "]" * 2000,  # nesting libyaml refuses
        "a: b: c\n",
        "a: \x07\n",  # a control character
        "é: \u2028x\n- y\n",
        "k: !!binary aGk=\n",
        "a: &x [*x]\n",
        "key: 0x1F\nother: 1_000\nwhen: 2024-01-01\nyes: on\n",
    ],
)
def test_problems_and_oddities_are_worded_as_the_pure_loader_words_them(text, monkeypatch):
    assert _parse(text, monkeypatch, True) == _parse(text, monkeypatch, False)
