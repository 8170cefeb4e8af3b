"""The questions of a technique, read from its pydantic model (a new technique is one module).

Every field of a ``plan:`` model except the ``technique`` discriminator becomes a question,
required fields first, in declaration order: a target field asks for a target, a list of
targets for a count and the targets, a ``Literal`` for one of its values, numbers within the
field's bounds. A model may refine this with a class attribute ``wizard`` mapping a field name to
hints: ``when`` (ask only if other answers have these values), ``required`` (no empty answer),
``unit`` and ``scale`` (ask in another unit, e.g. mm for a width in m), ``ask: False`` (never).
"""

from __future__ import annotations

import ast
import inspect
import itertools
import textwrap
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Literal, Union

import annotated_types
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

Kind = Literal["target", "targets", "choice", "number", "integer", "numbers", "flag", "text"]


@dataclass(frozen=True, slots=True)
class FieldQuestion:
    """One field of a technique, as the wizard asks it.

    Attributes:
        name: the field name.
        kind: how it is asked.
        required: no empty answer.
        default: the model's default (``None`` when the field has none or it is ``None``).
        doc: the field's docstring (first line), or "".
        choices: the allowed values of a ``choice``.
        start: a target that may also be ``previous``.
        low, high: bounds of a number (``None``: unbounded); ``low_open``/``high_open``: strict.
        unit: the unit asked in (from ``[..]`` in the docstring, or the ``unit`` hint).
        scale: factor from the asked unit to the file's.
        when: ask only when these fields were answered with one of these values.
        angles: the value is in the file's angle unit (joint vectors).
    """

    name: str
    kind: Kind
    required: bool
    default: Any = None
    doc: str = ""
    choices: tuple[str, ...] = ()
    start: bool = False
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    unit: str = ""
    scale: float = 1.0
    when: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The field name as words."""
        return self.name.replace("_", " ")

    def bounds(self) -> str:
        """The allowed range in interval notation, or ""."""
        if self.low is None and self.high is None:
            return ""
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        low = "-inf" if self.low is None else f"{self.low / self.scale:g}"
        high = "inf" if self.high is None else f"{self.high / self.scale:g}"
        return f"{left}{low}, {high}{right}"

    def describe(self) -> str:
        """One line for the docs: name, unit, optional or not, condition."""
        text = f"`{self.name}`" + (f" [{self.unit}]" if self.unit else "")
        if not self.required:
            text += " (optional)"
        if self.when:
            text += " if " + " and ".join(f"{k} is {'/'.join(v)}" for k, v in self.when.items())
        return text

    def check_number(self, value: float) -> str | None:
        """Why ``value`` (in the file's unit) is out of range, or None."""
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return f"a number in {self.bounds()}"
        if self.high is not None and (value >= self.high if self.high_open else value > self.high):
            return f"a number in {self.bounds()}"
        return None


def _docstrings(cls: type) -> dict[str, str]:
    """Attribute docstrings (a string literal right below a field) of ``cls`` and its bases."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        try:
            source = textwrap.dedent(inspect.getsource(klass))
        except (OSError, TypeError):
            continue
        try:
            body = ast.parse(source).body
        except SyntaxError:
            continue
        if not body or not isinstance(body[0], ast.ClassDef):
            continue
        statements = body[0].body
        for first, second in itertools.pairwise(statements):
            if (
                isinstance(first, ast.AnnAssign)
                and isinstance(first.target, ast.Name)
                and isinstance(second, ast.Expr)
                and isinstance(second.value, ast.Constant)
                and isinstance(second.value.value, str)
            ):
                docs[first.target.id] = second.value.value.strip().splitlines()[0]
    return docs


def _strip(annotation: Any) -> tuple[Any, list[Any]]:
    """Remove ``Annotated`` layers; return the bare type and the metadata found."""
    metadata: list[Any] = []
    while typing.get_origin(annotation) is typing.Annotated:
        args = typing.get_args(annotation)
        annotation, metadata = args[0], [*metadata, *args[1:]]
    return annotation, metadata


def _members(annotation: Any) -> list[Any]:
    """The members of a union (bare), or ``[annotation]``."""
    annotation, _ = _strip(annotation)
    if typing.get_origin(annotation) in (Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(annotation):
            out += _members(arg)
        return out
    return [annotation]


def _union_metadata(annotation: Any) -> list[Any]:
    """The ``Annotated`` metadata of ``annotation`` and of each member of its union."""
    annotation, metadata = _strip(annotation)
    if typing.get_origin(annotation) in (Union, types.UnionType):
        for arg in typing.get_args(annotation):
            metadata += _union_metadata(arg)
    return metadata


def _is_target(members: list[Any]) -> bool:
    from paci_cli.formats.targets import JointTarget, LocationTarget, PoseTarget

    return any(m in (JointTarget, PoseTarget, LocationTarget) for m in members)


def _bounds(metadata: list[Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in metadata:
        items = item.metadata if isinstance(item, FieldInfo) else [item]
        for bound in items:
            if isinstance(bound, annotated_types.Gt):
                out |= {"low": float(bound.gt), "low_open": True}  # type: ignore[arg-type]
            elif isinstance(bound, annotated_types.Ge):
                out |= {"low": float(bound.ge), "low_open": False}  # type: ignore[arg-type]
            elif isinstance(bound, annotated_types.Lt):
                out |= {"high": float(bound.lt), "high_open": True}  # type: ignore[arg-type]
            elif isinstance(bound, annotated_types.Le):
                out |= {"high": float(bound.le), "high_open": False}  # type: ignore[arg-type]
    return out


def _unit(doc: str) -> str:
    if "[" in doc and "]" in doc.split("[", 1)[1]:
        return doc.split("[", 1)[1].split("]", 1)[0]
    return ""


def field_question(name: str, info: FieldInfo, doc: str, hints: dict[str, Any]) -> FieldQuestion:
    """How the wizard asks field ``name`` of a technique model."""
    members = [m for m in _members(info.annotation) if m is not type(None)]
    optional = len(members) < len(_members(info.annotation)) or not info.is_required()
    default: Any = None
    if info.default is not PydanticUndefined:
        default = info.default
    elif info.default_factory is not None:
        default = info.default_factory()  # type: ignore[call-arg]
    kind: Kind = "text"
    extra: dict[str, Any] = {}
    literals = [a for m in members if typing.get_origin(m) is Literal for a in typing.get_args(m)]
    if _is_target(members):
        kind = "target"
        extra["start"] = "previous" in literals
    elif literals:
        kind, extra["choices"] = "choice", tuple(str(a) for a in literals)
    elif members and typing.get_origin(members[0]) is list:
        (item,) = typing.get_args(members[0]) or (Any,)
        if _is_target(_members(item)):
            kind = "targets"
        else:
            kind = "numbers"
            extra |= _bounds(_strip(item)[1])
    elif members and members[0] is bool:
        kind = "flag"
    elif members and members[0] in (int, float):
        kind = "integer" if members[0] is int else "number"
        extra |= _bounds([*info.metadata, *_union_metadata(info.annotation)])
    unit = str(hints.get("unit", _unit(doc)))
    return FieldQuestion(
        name=name,
        kind=kind,
        required=bool(hints.get("required", not optional)),
        default=default,
        doc=doc,
        unit=unit,
        scale=float(hints.get("scale", 1.0)),
        when={k: tuple(v) for k, v in hints.get("when", {}).items()},
        **extra,
    )


def technique_questions(spec: type[Any]) -> list[FieldQuestion]:
    """The questions of a technique model: required fields first, then optional ones."""
    hints: dict[str, dict[str, Any]] = getattr(spec, "wizard", {})
    docs = _docstrings(spec)
    out = [
        field_question(name, info, docs.get(name, ""), hints.get(name, {}))
        for name, info in spec.model_fields.items()
        if name != "technique" and hints.get(name, {}).get("ask", True)
    ]
    return [q for q in out if q.required] + [q for q in out if not q.required]
