"""Strict YAML loading that keeps node positions.

PyYAML alone keeps the last of two duplicate keys, expands aliases without bound and forgets where
a value came from. This loader composes the node graph with libyaml (``yaml.CSafeLoader``; with
the pure-Python ``yaml.SafeLoader`` when libyaml is missing, and to word every syntax error the
same way), then builds plain Python data itself: duplicate keys, merge keys, unknown tags,
oversized files and alias bombs become diagnostics, and every mapping and sequence remembers the
position of each of its entries, so later
validation errors can point at ``file:line:col``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from paci_cli.errors import Diagnostic
from paci_cli.io import InputError, read_bytes_bounded

MAX_FILE_BYTES = 1 << 20
"""Largest task file paci reads [bytes]."""

MAX_NODES = 200_000
"""Largest number of YAML nodes after alias expansion."""

MAX_DEPTH = 64
"""Deepest nesting of mappings and sequences."""

_SCALAR_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_MAX_DIGITS = 4300
"""Python converts integers of at most this many digits from text."""
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"
_MERGE = "tag:yaml.org,2002:merge"
_LIBYAML: bool = getattr(yaml, "__with_libyaml__", False)


@dataclass(frozen=True, slots=True)
class Mark:
    """A position in a source file (1-based line and column)."""

    file: str
    line: int
    col: int


class LocDict(dict[Any, Any]):
    """A mapping that remembers where it and each of its keys and values stand in the source."""

    mark: Mark
    key_marks: dict[Any, Mark]
    value_marks: dict[Any, Mark]

    def __init__(self, mark: Mark) -> None:
        super().__init__()
        self.mark = mark
        self.key_marks = {}
        self.value_marks = {}


class LocList(list[Any]):
    """A sequence that remembers where it and each of its items stand in the source."""

    mark: Mark
    item_marks: list[Mark]

    def __init__(self, mark: Mark) -> None:
        super().__init__()
        self.mark = mark
        self.item_marks = []


class YamlLoadError(Exception):
    """Raised by :func:`load_yaml_file` with every problem found."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        super().__init__(diagnostics[0].format_text() if diagnostics else "YAML error")
        self.diagnostics = diagnostics


class _Builder:
    """Turns a composed node graph into LocDict/LocList/scalars, collecting problems."""

    def __init__(self, loader: yaml.SafeLoader, file: str) -> None:
        self.loader = loader
        self.file = file
        self.nodes = 0
        self.problems: list[Diagnostic] = []
        self.aborted = False

    def mark(self, node: yaml.Node) -> Mark:
        return Mark(self.file, node.start_mark.line + 1, node.start_mark.column + 1)

    def problem(self, node: yaml.Node, code: str, message: str, hint: str | None = None) -> None:
        m = self.mark(node)
        self.problems.append(Diagnostic(self.file, m.line, m.col, code, message, hint))

    def build(self, node: yaml.Node, depth: int = 0) -> Any:
        if self.aborted:
            return None
        self.nodes += 1
        if self.nodes > MAX_NODES:
            self.problem(
                node,
                "yaml-alias-bomb",
                f"the document expands to more than {MAX_NODES} nodes",
                "anchors and aliases (&a / *a) are expanded; write the data out or use `extends`",
            )
            self.aborted = True
            return None
        if depth > MAX_DEPTH:
            self.problem(node, "yaml-syntax", f"nesting deeper than {MAX_DEPTH} levels")
            self.aborted = True
            return None
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ:
                self.problem(node, "yaml-tag", f"tag {node.tag!r} is not accepted here")
            out = LocList(self.mark(node))
            for item in node.value:
                out.append(self.build(item, depth + 1))
                out.item_marks.append(self.mark(item))
            return out
        if isinstance(node, yaml.MappingNode):
            return self.mapping(node, depth)
        self.problem(node, "yaml-syntax", "unsupported YAML node")  # pragma: no cover
        return None

    def scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag in _SCALAR_TAGS:
            try:
                return self.loader.construct_object(node)
            except (ValueError, TypeError, KeyError, OverflowError, yaml.YAMLError):
                kind = node.tag.rsplit(":", 1)[-1]
                shown = node.value if len(node.value) <= 40 else node.value[:40] + "..."
                self.problem(
                    node,
                    "value",
                    f"{shown!r} is not a valid {kind}",
                    "write the value plainly (no YAML tag), e.g. 0.05; integers have at most "
                    f"{_MAX_DIGITS} digits",
                )
                return None
        if node.tag == _TIMESTAMP:
            return node.value  # a date written bare stays the text the user wrote
        self.problem(
            node, "yaml-tag", f"tag {node.tag!r} is not accepted", "write plain data, no YAML tags"
        )
        return node.value

    def mapping(self, node: yaml.MappingNode, depth: int) -> LocDict:
        if node.tag != _MAP:
            self.problem(node, "yaml-tag", f"tag {node.tag!r} is not accepted here")
        out = LocDict(self.mark(node))
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE:
                self.problem(
                    key_node,
                    "yaml-tag",
                    "merge keys (<<) are not supported",
                    "put shared values under `defaults:` or in a parent file named by `extends`",
                )
                continue
            key = self.build(key_node, depth + 1)
            if isinstance(key, list | dict):
                self.problem(key_node, "type", "a mapping key must be a plain value")
                continue
            if key in out:
                first = out.key_marks[key]
                self.problem(
                    key_node,
                    "duplicate-key",
                    f"duplicate key {key!r} (first defined at line {first.line})",
                    "remove one of the two; YAML would silently keep only the last",
                )
                continue
            out.key_marks[key] = self.mark(key_node)
            out.value_marks[key] = self.mark(value_node)
            out[key] = self.build(value_node, depth + 1)
        return out


def _problem_from_yaml_error(file: str, exc: yaml.YAMLError) -> Diagnostic:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    context = getattr(exc, "context", None)
    message = f"{problem}" + (f" ({context})" if context else "")
    if mark is None:
        return Diagnostic(file, 1, 1, "yaml-syntax", message)
    return Diagnostic(file, mark.line + 1, mark.column + 1, "yaml-syntax", message)


def _encoding_error(text: str, file: str, position: int, character: int) -> YamlLoadError:
    line = text[:position].count("\n") + 1
    col = position - (text.rfind("\n", 0, position) + 1) + 1
    message = f"character #x{character:04x} is not allowed"
    return YamlLoadError([Diagnostic(file, line, col, "encoding", message)])


def _compose_fast(text: str) -> tuple[yaml.SafeLoader, yaml.Node | None] | None:
    """The node graph composed by libyaml, or ``None`` when the pure-Python loader must say why.

    libyaml words syntax errors differently; on any problem the caller composes again with the
    pure-Python loader, so diagnostics do not depend on which one is installed.
    """
    if not _LIBYAML:
        return None
    loader: Any = yaml.CSafeLoader(text)
    try:
        return loader, loader.get_single_node()
    except (yaml.YAMLError, RecursionError):
        loader.dispose()
        return None


def _compose_pure(text: str, file: str) -> tuple[yaml.SafeLoader, yaml.Node | None]:
    try:
        loader = yaml.SafeLoader(text)
    except yaml.reader.ReaderError as exc:
        raise _encoding_error(text, file, exc.position, exc.character) from None
    try:
        return loader, loader.get_single_node()
    except yaml.YAMLError as exc:
        loader.dispose()
        raise YamlLoadError([_problem_from_yaml_error(file, exc)]) from None
    except RecursionError:
        loader.dispose()
        diag = Diagnostic(file, 1, 1, "yaml-syntax", f"nesting deeper than {MAX_DEPTH} levels")
        raise YamlLoadError([diag]) from None


def parse_yaml_text(text: str, file: str) -> Any:
    """Parse one YAML document strictly.

    Args:
        text: the document.
        file: the name to put in diagnostics.

    Returns:
        Plain data: LocDict / LocList / str / int / float / bool / None.

    Raises:
        YamlLoadError: with every problem found.
    """
    unprintable = yaml.reader.Reader.NON_PRINTABLE.search(text)  # what SafeLoader refuses
    if unprintable is not None:
        raise _encoding_error(text, file, unprintable.start(), ord(unprintable.group()))
    composed = _compose_fast(text) or _compose_pure(text, file)
    loader, node = composed
    try:
        if node is None:
            return None
        builder = _Builder(loader, file)
        try:
            data = builder.build(node)
        except yaml.YAMLError as exc:  # a scalar that fails to construct
            builder.problems.append(_problem_from_yaml_error(file, exc))
            data = None
        if builder.problems:
            raise YamlLoadError(builder.problems)
        return data
    finally:
        loader.dispose()


def read_text_file(path: Path, display: str, max_bytes: int = MAX_FILE_BYTES) -> str:
    """Read a UTF-8 text file (a leading BOM is dropped) with a size bound.

    Raises:
        YamlLoadError: the file is missing, not a regular file, too large or not UTF-8.
    """
    try:
        raw = read_bytes_bounded(path, max_bytes)
    except InputError as exc:
        message = (
            f"no such file: {display}" if exc.reason == "no such file" else f"{display}: {exc}"
        )
        raise YamlLoadError([Diagnostic(display, 0, 0, exc.code, message)]) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise YamlLoadError(
            [Diagnostic(display, line, col, "encoding", "the file is not valid UTF-8 text")]
        ) from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise YamlLoadError(
            [Diagnostic(display, line, 1, "encoding", "the file contains a NUL byte")]
        )
    return text


def load_yaml_file(path: Path, display: str | None = None) -> Any:
    """Read and strictly parse a YAML file (see :func:`parse_yaml_text`)."""
    name = display if display is not None else str(path)
    return parse_yaml_text(read_text_file(path, name), name)
