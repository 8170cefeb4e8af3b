"""Round-trip editing: apply the changes of an edit to the file's own text (ruamel.yaml).

Only what changed is rewritten: comments (the ``# yaml-language-server`` schema line
included), key order, block or flow style and the spelling of numbers that did not change stay
as the user wrote them. A changed collection keeps the flow or block style of the one it
replaces; new segments look like their siblings (block entries, flow values).
"""

from __future__ import annotations

import io
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.scalarstring import SingleQuotedScalarString
from ruamel.yaml.util import load_yaml_guess_indent


def _fresh(value: Any, flow: bool, children_flow: bool = True) -> Any:
    """Plain data as ruamel nodes; collections in flow style when ``flow``."""
    if isinstance(value, dict):
        node: Any = CommentedMap()
        for key, item in value.items():
            node[key] = _fresh(item, children_flow, children_flow)
    elif isinstance(value, list):
        node = CommentedSeq([_fresh(item, children_flow, children_flow) for item in value])
    elif isinstance(value, str):
        return _quoted_if_needed(value)
    else:
        return value
    if flow:
        node.fa.set_flow_style()
    else:
        node.fa.set_block_style()
    return node


def _quoted_if_needed(text: str) -> Any:
    """``text``, quoted when paci's YAML 1.1 reader would not read it back as this string."""
    import yaml

    tag = yaml.resolver.Resolver().resolve(yaml.ScalarNode, text, (True, False))  # type: ignore[no-untyped-call]
    return SingleQuotedScalarString(text) if tag != "tag:yaml.org,2002:str" else text


def _is_flow(node: Any) -> bool:
    return bool(isinstance(node, CommentedMap | CommentedSeq) and node.fa.flow_style())


def _by_id(items: list[Any]) -> list[Any] | None:
    """The ids of a list of segment-like mappings, or None if it is not one."""
    if not items or not all(isinstance(i, dict) and "id" in i for i in items):
        return None
    ids = [i["id"] for i in items]
    return ids if len(set(map(str, ids))) == len(ids) else None


def _replace(node: Any, old: Any, new: Any) -> Any:
    """The node that holds ``new`` where ``node`` held ``old`` (changed in place if possible)."""
    if isinstance(node, CommentedMap) and isinstance(old, dict) and isinstance(new, dict):
        apply_changes(node, old, new)
        return node
    if isinstance(node, CommentedSeq) and isinstance(old, list) and isinstance(new, list):
        before, after = _by_id(old), _by_id(new)
        if before is not None and after is not None and after[: len(before)] == before:
            for k, (o, n) in enumerate(zip(old, new, strict=False)):
                if o != n:
                    node[k] = _replace(node[k], o, n)
            sibling = node[0] if len(node) else None
            for item in new[len(old) :]:
                node.append(_segment_like(item, sibling))
            return node
        if len(old) == len(new):
            for k, (o, n) in enumerate(zip(old, new, strict=True)):
                if o != n:
                    node[k] = _replace(node[k], o, n)
            return node
        if before is not None and after is not None:  # deleted or moved segments
            kept = {str(i): node[k] for k, i in enumerate(before)}
            fresh = CommentedSeq()
            sibling = node[0] if len(node) else None
            for item in new:
                if str(item["id"]) in kept:
                    o = old[before.index(item["id"])]
                    fresh.append(_replace(kept[str(item["id"])], o, item))
                else:
                    fresh.append(_segment_like(item, sibling))
            return fresh
    flow = _is_flow(node) if isinstance(node, CommentedMap | CommentedSeq) else True
    return _fresh(new, flow)


def _segment_like(item: Any, sibling: Any) -> Any:
    """A new list entry styled like ``sibling`` (block entry, values styled like its own)."""
    if not isinstance(item, dict) or not isinstance(sibling, CommentedMap):
        return _fresh(item, _is_flow(sibling))
    node = CommentedMap()
    for key, value in item.items():
        like = sibling.get(key)
        node[key] = _fresh(value, _is_flow(like) if like is not None else True)
    if _is_flow(sibling):
        node.fa.set_flow_style()
    return node


def apply_changes(node: CommentedMap, old: dict[str, Any], new: dict[str, Any]) -> None:
    """Turn ``node`` (which holds ``old``) into ``new``, touching only what differs."""
    for key in [k for k in old if k not in new]:
        if key in node:
            del node[key]
    for index, (key, value) in enumerate(new.items()):
        if key in old and key in node:
            if old[key] != value:
                node[key] = _replace(node[key], old[key], value)
            continue
        previous = [k for k in list(new)[:index] if k in node]
        position = list(node).index(previous[-1]) + 1 if previous else 0
        node.insert(position, key, _fresh(value, isinstance(value, dict) and key != "scene"))


def edited_text(text: str, old: dict[str, Any], new: dict[str, Any]) -> str:
    """``text`` (a task file holding ``old``) changed to hold ``new``.

    Args:
        text: the file as the user wrote it.
        old: its data as loaded (plain dicts and lists).
        new: the edited data.

    Returns:
        The new text; ``text`` itself when nothing changed.
    """
    if old == new:
        return text
    crlf = "\r\n" in text  # a Windows file stays one
    text = text.replace("\r\n", "\n")
    _, indent, offset = load_yaml_guess_indent(text)
    yaml = YAML(typ="rt")
    yaml.preserve_quotes = True
    yaml.brace_single_entry_mapping_in_flow_sequence = True
    yaml.width = 4096
    yaml.indent(
        mapping=max(2, (indent or 2) - (offset or 0)), sequence=indent or 2, offset=offset or 0
    )
    document = yaml.load(text)
    if not isinstance(document, CommentedMap):  # pragma: no cover - paci's loader said mapping
        raise ValueError("the task file is not a mapping")
    apply_changes(document, old, new)
    out = io.StringIO()
    yaml.dump(document, out)
    result = out.getvalue()
    return result.replace("\n", "\r\n") if crlf else result
