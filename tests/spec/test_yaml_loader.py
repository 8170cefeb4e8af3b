from __future__ import annotations

import pytest

from paci_cli.formats.yaml_loader import (
    MAX_FILE_BYTES,
    LocDict,
    LocList,
    YamlLoadError,
    load_yaml_file,
    parse_yaml_text,
)


def test_positions_of_keys_values_and_items():
    data = parse_yaml_text("a: 1\nb:\n  - x\n  - {c: 2}\n", "f.yaml")
    assert isinstance(data, LocDict)
    assert (data.key_marks["b"].line, data.key_marks["b"].col) == (2, 1)
    items = data["b"]
    assert isinstance(items, LocList)
    assert [(m.line, m.col) for m in items.item_marks] == [(3, 5), (4, 5)]
    assert items[1].value_marks["c"].line == 4


def test_duplicate_keys_are_rejected_with_both_lines():
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("a: 1\nb: 2\na: 3\n", "f.yaml")
    (diag,) = err.value.diagnostics
    assert diag.code == "duplicate-key"
    assert (diag.line, diag.col) == (3, 1)
    assert "first defined at line 1" in diag.message


def test_duplicate_keys_in_nested_flow_mapping():
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("x: {k: 1, k: 2}\n", "f.yaml")
    assert err.value.diagnostics[0].code == "duplicate-key"


def test_alias_expansion_is_bounded():
    levels = ["a0: &a0 [" + ", ".join(["x"] * 10) + "]"]
    for i in range(1, 8):
        levels.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("\n".join(levels), "f.yaml")
    assert err.value.diagnostics[0].code == "yaml-alias-bomb"


def test_small_aliases_are_expanded():
    data = parse_yaml_text("a: &p [1, 2]\nb: *p\n", "f.yaml")
    assert data["b"] == [1, 2]


def test_recursive_alias_does_not_hang():
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("a: &a [*a]\n", "f.yaml")
    assert err.value.diagnostics[0].code in {"yaml-alias-bomb", "yaml-syntax"}


def test_deep_nesting_is_an_error_not_a_crash():
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("[" * 5000 + "]" * 5000, "f.yaml")
    assert err.value.diagnostics[0].code == "yaml-syntax"


def test_tags_and_merge_keys_are_rejected():
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("a: !!python/name:os.system x\n", "f.yaml")
    assert err.value.diagnostics[0].code == "yaml-tag"
    with pytest.raises(YamlLoadError) as err:
        parse_yaml_text("b: &b {x: 1}\nc: {<<: *b}\n", "f.yaml")
    assert "merge keys" in err.value.diagnostics[0].message


def test_bare_dates_stay_text():
    assert parse_yaml_text("d: 2024-01-02\n", "f.yaml") == {"d": "2024-01-02"}


def test_file_size_and_encoding(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(YamlLoadError) as err:
        load_yaml_file(big)
    assert err.value.diagnostics[0].code == "file-too-large"
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(YamlLoadError) as err:
        load_yaml_file(latin)
    assert err.value.diagnostics[0].code == "encoding"
    with pytest.raises(YamlLoadError) as err:
        load_yaml_file(tmp_path / "missing.yaml")
    assert err.value.diagnostics[0].code == "file-not-found"
