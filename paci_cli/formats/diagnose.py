"""Turn pydantic validation errors into located diagnostics with hints."""

from __future__ import annotations

import types
import typing
from collections.abc import Sequence
from typing import Any, NamedTuple

from pydantic import BaseModel, ValidationError

from paci_cli.errors import CODES, Diagnostic
from paci_cli.formats.yaml_loader import LocDict, LocList, Mark
from paci_cli.registry import did_you_mean

Loc = tuple[str | int, ...]

_TYPE_NAMES = {
    "float_type": "a number",
    "int_type": "an integer",
    "string_type": "a string",
    "bool_type": "true or false",
    "list_type": "a list",
    "dict_type": "a mapping",
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
    "literal_error": "one of the allowed values",
}

_FAMILY_BY_DISCRIMINATOR = {"technique": "technique", "kind": "kind"}


class Located(NamedTuple):
    """Where a loc points in the source data."""

    mark: Mark | None
    path: str
    parent: Any
    last_key: str | int | None
    found: bool


def format_path(parts: Sequence[str | int]) -> str:
    """``('segments', 3, 'plan')`` → ``segments[3].plan``."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(document)"


def locate(data: Any, loc: Loc, key_mark: bool = False) -> Located:
    """Follow ``loc`` through the loaded data, skipping union tags pydantic inserts.

    Args:
        data: the loaded (LocDict/LocList) document.
        loc: a pydantic error location.
        key_mark: point at the key of the last element rather than at its value.
    """
    node = data
    mark: Mark | None = data.mark if isinstance(data, LocDict | LocList) else None
    parts: list[str | int] = []
    parent: Any = None
    last: str | int | None = None
    for i, element in enumerate(loc):
        is_last = i == len(loc) - 1
        if isinstance(node, LocDict) and element in node:
            parent, last = node, element
            parts.append(element)
            mark = node.key_marks[element] if (key_mark and is_last) else node.value_marks[element]
            node = node[element]
        elif isinstance(node, LocList) and isinstance(element, int) and 0 <= element < len(node):
            parent, last = node, element
            parts.append(element)
            mark = node.item_marks[element]
            node = node[element]
        elif is_last and isinstance(node, LocDict) and isinstance(element, str):
            # a missing field: point at the mapping that lacks it
            return Located(node.mark, format_path(parts), node, element, False)
        # anything else is a tag of a union (or a validator name): skip it
    return Located(mark, format_path(parts), parent, last, True)


def _unwrap(annotation: Any) -> Any:
    while typing.get_origin(annotation) is typing.Annotated:
        annotation = typing.get_args(annotation)[0]
    return annotation


def _union_members(annotation: Any) -> list[Any]:
    annotation = _unwrap(annotation)
    origin = typing.get_origin(annotation)
    if origin is typing.Union or origin is types.UnionType:
        return [m for m in typing.get_args(annotation) if m is not type(None)]
    return [annotation]


def _member_tag(member: Any) -> str | None:
    if typing.get_origin(member) is typing.Annotated:
        for meta in typing.get_args(member)[1:]:
            tag = getattr(meta, "tag", None)
            if isinstance(tag, str):
                return tag
    member = _unwrap(member)
    if isinstance(member, type) and issubclass(member, BaseModel):
        for name in ("technique", "kind"):
            field = member.model_fields.get(name)
            if field is not None and typing.get_origin(field.annotation) is typing.Literal:
                return str(typing.get_args(field.annotation)[0])
    return None


def fields_at(root: type[BaseModel], loc: Loc) -> list[str]:
    """Names of the fields of the model found at ``loc`` (empty when not a model)."""
    current: Any = root
    for element in loc:
        members = _union_members(current)
        model = next(
            (m for m in map(_unwrap, members) if isinstance(m, type) and issubclass(m, BaseModel)),
            None,
        )
        if len(members) > 1:
            tagged = [m for m in members if _member_tag(m) == element]
            if tagged:
                current = tagged[0]
                continue
        single = _unwrap(members[0]) if members else None
        if isinstance(element, int):
            args = typing.get_args(single)
            current = args[0] if args else None
        elif model is not None and element in model.model_fields:
            current = model.model_fields[element].annotation
        elif typing.get_origin(single) is dict:
            current = typing.get_args(single)[1]
        else:
            return []
    members = [m for m in map(_unwrap, _union_members(current))]
    for m in members:
        if isinstance(m, type) and issubclass(m, BaseModel):
            return list(m.model_fields)
    return []


def _diag(mark: Mark | None, file: str, code: str, message: str, hint: str | None) -> Diagnostic:
    if mark is None:
        return Diagnostic(file, 1, 1, code, message, hint)
    return Diagnostic(mark.file, mark.line, mark.col, code, message, hint)


def _choices_hint(value: str, choices: list[str], list_them: bool = True) -> str | None:
    close = did_you_mean(value, choices)
    if close:
        return f"did you mean '{close}'?"
    return "expected one of: " + ", ".join(choices) if list_them else None


def _tags(ctx: dict[str, Any]) -> list[str]:
    return [t.strip().strip("'") for t in str(ctx.get("expected_tags", "")).split(",") if t]


def _literal_choices(ctx: dict[str, Any]) -> list[str]:
    text = str(ctx.get("expected", "")).replace(" or ", ", ")
    return [t.strip().strip("'") for t in text.split(",") if t.strip()]


def diagnostics_from_validation(
    exc: ValidationError, data: Any, file: str, root: type[BaseModel]
) -> list[Diagnostic]:
    """Convert every error of ``exc`` into a Diagnostic located in ``data``."""
    out: list[Diagnostic] = []
    for error in exc.errors(include_url=False):
        kind = str(error["type"])
        loc: Loc = tuple(error["loc"])
        ctx: dict[str, Any] = dict(error.get("ctx") or {})
        value = error.get("input")
        hint: str | None
        if kind == "extra_forbidden":
            where = locate(data, loc, key_mark=True)
            key = str(loc[-1])
            allowed = fields_at(root, loc[:-1])
            close = did_you_mean(key, allowed) if allowed else None
            if close:
                hint = f"did you mean '{close}'?"
            else:
                hint = "allowed fields: " + ", ".join(allowed) if allowed else None
            parent = where.path.rsplit(".", 1)[0] if "." in where.path else ""
            text = f"unknown field '{key}'" + (f" in {parent}" if parent else "")
            out.append(_diag(where.mark, file, "unknown-field", text, hint))
            continue
        if kind == "missing":
            where = locate(data, loc)
            key = str(loc[-1])
            within = f" in {where.path}" if where.path != "(document)" else ""
            out.append(
                _diag(where.mark, file, "missing-field", f"missing field '{key}'{within}", None)
            )
            continue
        if "key" in ctx:  # a validator pointing at one key of a mapping
            loc = (*loc, ctx["key"])
            where = locate(data, loc, key_mark=True)
        else:
            where = locate(data, loc)
        path = where.path
        if kind in ("union_tag_invalid", "union_tag_not_found"):
            discriminator = str(ctx.get("discriminator", "")).strip("'")
            tags = _tags(ctx)
            family = "technique" if discriminator == "technique" else _kind_family(path)
            if kind == "union_tag_not_found":
                where = locate(data, (*loc, discriminator))
                out.append(
                    _diag(
                        where.mark,
                        file,
                        "missing-field",
                        f"missing field '{discriminator}' in {path}",
                        "one of: " + ", ".join(tags) if tags else None,
                    )
                )
            else:
                tag = str(ctx.get("tag", ""))
                where = locate(data, (*loc, discriminator))
                out.append(
                    _diag(
                        where.mark,
                        file,
                        "unknown-kind",
                        f"unknown {family} '{tag}'",
                        _choices_hint(tag, tags),
                    )
                )
            continue
        if kind == "literal_error":
            choices = _literal_choices(ctx)
            if loc == ("version",):
                out.append(
                    _diag(
                        where.mark,
                        file,
                        "unsupported-version",
                        f"task file version {value!r} is not supported",
                        "this paci reads version 1",
                    )
                )
            elif loc and loc[-1] == "planner":
                out.append(
                    _diag(
                        where.mark,
                        file,
                        "unknown-planner",
                        f"unknown planner '{value}'",
                        _choices_hint(str(value), choices),
                    )
                )
            else:
                out.append(
                    _diag(
                        where.mark,
                        file,
                        "value",
                        f"{path}: {value!r} is not one of {', '.join(choices)}",
                        _choices_hint(str(value), choices, list_them=False)
                        if isinstance(value, str)
                        else None,
                    )
                )
            continue
        if kind in CODES:  # our own PydanticCustomError codes
            hint = ctx.get("hint")
            out.append(_diag(where.mark, file, kind, f"{path}: {error['msg']}", hint))
            continue
        if kind == "target":
            out.append(_diag(where.mark, file, "type", f"{path}: {error['msg']}", None))
            continue
        if kind in _TYPE_NAMES:
            got = _describe(value)
            out.append(
                _diag(
                    where.mark,
                    file,
                    "type",
                    f"{path}: expected {_TYPE_NAMES[kind]}, got {got}",
                    None,
                )
            )
            continue
        if kind == "finite_number":
            out.append(
                _diag(
                    where.mark, file, "value", f"{path}: must be a finite number, not {value}", None
                )
            )
            continue
        if kind in ("too_short", "too_long"):
            wanted = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
            actual = ctx.get("actual_length")
            limits = (ctx.get("min_length"), ctx.get("max_length"))
            expected = (
                f"exactly {wanted}"
                if _exact_length(root, loc)
                else (f"at least {limits[0]}" if kind == "too_short" else f"at most {limits[1]}")
            )
            out.append(
                _diag(
                    where.mark,
                    file,
                    "value",
                    f"{path}: expected {expected} item(s), got {actual}",
                    None,
                )
            )
            continue
        bounds = {
            "greater_than": ">",
            "greater_than_equal": ">=",
            "less_than": "<",
            "less_than_equal": "<=",
        }
        if kind in bounds:
            limit = next(iter(ctx.values()), "?")
            limit = f"{limit:g}" if isinstance(limit, int | float) else limit
            out.append(
                _diag(
                    where.mark,
                    file,
                    "value",
                    f"{path} = {value!r} must be {bounds[kind]} {limit}",
                    None,
                )
            )
            continue
        if kind == "string_pattern_mismatch":
            out.append(
                _diag(
                    where.mark,
                    file,
                    "value",
                    f"{path}: {value!r} is not a valid name",
                    "use letters, digits, '_', '.' and '-' only",
                )
            )
            continue
        out.append(_diag(where.mark, file, "value", f"{path}: {error['msg']}", None))
    return out


def _kind_family(path: str) -> str:
    if path.endswith("behavior"):
        return "behavior"
    if ".obstacles[" in path or path.startswith("scene.obstacles"):
        return "obstacle kind"
    return "kind"


def _exact_length(root: type[BaseModel], loc: Loc) -> bool:
    """Whether the list at ``loc`` has a fixed length (xyz, rpy, quat, size)."""
    return bool(loc) and loc[-1] in ("xyz", "rpy", "quat", "size", "offset")


def _describe(value: Any) -> str:
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"{str(value).lower()}"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"the string {value!r}"
    return f"{value!r}"
