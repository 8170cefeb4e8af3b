"""Seeded mutators: structure-aware (YAML, JSON, CSV, URDF) and byte-level.

Each takes the seed input and a ``random.Random`` and returns a hostile variant; the same seed
gives the same variant, so every finding is reproducible from its seed.
"""

from __future__ import annotations

import copy
import json
import random
import xml.etree.ElementTree as ET
from typing import Any

import yaml

HOSTILE_VALUES: list[Any] = [
    None,
    True,
    False,
    0,
    -1,
    1,
    2.5,
    -1e-9,
    1e308,
    -1e308,
    10**30,
    float("nan"),
    float("inf"),
    "",
    "x",
    "x" * 300,
    "\x00",
    "/dev/zero",
    "../../../../etc/passwd",
    [],
    {},
    [[1, 2]],
    {"id": ["transfer"]},
    [0, 0, 0],
    [0.0] * 7,
    [1e9, -1e9, 0, 0, 0, 0],
    {"joints": [0, 0]},
    ["a", "b"],
]
"""Values a structure-aware mutation puts in place of another."""

HOSTILE_TOKENS = [
    "!!float x",
    "!!int x",
    "!!int 1.5",
    "!!bool maybe",
    "!!null x",
    "!!str [a]",
    "!!binary ###",
    "!!timestamp x",
    "!!python/object:os.system x",
    "&a [*a, *a]",
    "*nowhere",
    "1" * 5000,
    "1e400",
    "-.inf",
    ".nan",
    "0x1G",
    "0o9",
    '"\\x00"',
    '"\\uffff"',
    "'",
    "[",
    "{",
    "- - -",
    "? a",
    "<<: {a: 1}",
    "2026-01-01",
    "~",
]
"""YAML text put in place of a value (tags, aliases, malformed flow)."""

HOSTILE_BYTES = [b"\x00", b"\xff", b"\xfe\xff", b"\xef\xbb\xbf", b"\r", b"\t", b"\xc3", b"\n\n"]


def byte_mutate(data: bytes, rng: random.Random) -> bytes:
    """Flip, insert, delete or truncate bytes (1 to 4 edits)."""
    out = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        action = rng.choice(["flip", "insert", "delete", "truncate", "bom"])
        at = rng.randrange(len(out) + 1)
        if action == "flip" and out:
            at = min(at, len(out) - 1)
            out[at] ^= 1 << rng.randrange(8)
        elif action == "insert":
            out[at:at] = rng.choice(HOSTILE_BYTES)
        elif action == "delete" and out:
            del out[at : at + rng.randint(1, 40)]
        elif action == "truncate":
            del out[at:]
        elif action == "bom":
            out[0:0] = b"\xef\xbb\xbf"
    return bytes(out)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            out += _paths(value, (*prefix, index))
    return out


def _set(root: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    node = root
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return root


def _delete(root: Any, path: tuple[Any, ...]) -> Any:
    if not path:
        return root
    node = root
    for key in path[:-1]:
        node = node[key]
    del node[path[-1]]
    return root


def data_mutate(data: Any, rng: random.Random, values: list[Any] | None = None) -> Any:
    """Replace, delete, duplicate or scale 1 to 3 nodes of plain data (a deep copy)."""
    out = copy.deepcopy(data)
    pool = values if values is not None else HOSTILE_VALUES
    for _ in range(rng.randint(1, 3)):
        paths = _paths(out)
        path = rng.choice(paths[1:] if len(paths) > 1 else paths)
        action = rng.choice(["replace", "replace", "delete", "duplicate", "scale", "extra"])
        node = out
        for key in path:
            node = node[key]
        if action == "replace":
            out = _set(out, path, copy.deepcopy(rng.choice(pool)))
        elif action == "delete":
            out = _delete(out, path)
        elif action == "duplicate" and isinstance(node, list) and node:
            node.insert(rng.randrange(len(node)), copy.deepcopy(rng.choice(node)))
        elif action == "scale" and isinstance(node, int | float) and not isinstance(node, bool):
            out = _set(out, path, node * rng.choice([-1, 0, 1e-6, 1.01, 10, 1e6]))
        elif action == "scale" and isinstance(node, list) and node:
            out = _set(out, path, node[: rng.randrange(len(node))])
        elif action == "extra" and isinstance(node, dict):
            node[rng.choice(["unknown", "id", "kind", "extends"])] = rng.choice(pool)
    return out


def yaml_mutate(text: str, rng: random.Random) -> str:
    """Mutate a YAML document: as data (then dumped), as text (tags, flow) or as bytes."""
    action = rng.choice(["data", "data", "token", "lines"])
    if action == "data":
        data = yaml.safe_load(text)
        return yaml.safe_dump(data_mutate(data, rng), sort_keys=False, allow_unicode=True)
    lines = text.splitlines()
    if action == "token":
        for _ in range(rng.randint(1, 2)):
            candidates = [i for i, line in enumerate(lines) if ": " in line]
            if not candidates:
                break
            i = rng.choice(candidates)
            head = lines[i].split(": ")[0]
            lines[i] = f"{head}: {rng.choice(HOSTILE_TOKENS)}"
        return "\n".join(lines) + "\n"
    for _ in range(rng.randint(1, 3)):
        if not lines:
            break
        i = rng.randrange(len(lines))
        move = rng.choice(["delete", "duplicate", "indent", "dedent"])
        if move == "delete":
            del lines[i]
        elif move == "duplicate":
            lines.insert(i, lines[i])
        elif move == "indent":
            lines[i] = "  " + lines[i]
        else:
            lines[i] = lines[i].lstrip()
    return "\n".join(lines) + "\n"


def json_mutate(data: dict[str, Any], rng: random.Random) -> dict[str, Any]:
    """Mutate plan data structurally (the caller re-seals it, as a hostile user would)."""
    mutated: dict[str, Any] = data_mutate(data, rng)
    return mutated


URDF_VALUES = ["nan", "1e400", "-1e400", "", "x", "0", "-3", "3", "1e-30", "tool", "l2", "j1"]


def urdf_mutate(text: str, rng: random.Random) -> str:
    """Mutate a URDF: attribute values, element removal or duplication, names, bytes."""
    if rng.random() < 0.2:
        return byte_mutate(text.encode(), rng).decode("utf-8", errors="surrogateescape")
    root = ET.fromstring(text)
    elements = list(root.iter())
    for _ in range(rng.randint(1, 3)):
        element = rng.choice(elements)
        action = rng.choice(["attribute", "attribute", "swap", "remove", "duplicate"])
        if action == "attribute" and element.attrib:
            key = rng.choice(sorted(element.attrib))
            element.set(key, rng.choice(URDF_VALUES))
        elif action == "swap" and element.tag == "limit":
            lower, upper = element.get("lower", "0"), element.get("upper", "0")
            element.set("lower", upper)
            element.set("upper", lower)
        elif action == "remove":
            for parent in root.iter():
                if element in list(parent):
                    parent.remove(element)
                    break
        elif action == "duplicate" and element is not root:
            root.append(copy.deepcopy(element))
    return ET.tostring(root, encoding="unicode")


def csv_mutate(text: str, rng: random.Random) -> str:
    """Mutate a trace: cells, rows, order, header, extreme times and positions."""
    lines = text.splitlines()
    cells = [
        "",
        "nan",
        "inf",
        "-1",
        "0",
        "1e9",
        "1e6",
        "-1e6",
        "1e-300",
        "x",
        "confirm",
        "estop",
        "forearm",
        '"',
        "\ufeff",
    ]
    for _ in range(rng.randint(1, 3)):
        if len(lines) < 2:
            break
        i = rng.randrange(len(lines))
        action = rng.choice(
            ["cell", "cell", "cell", "delete", "duplicate", "swap", "bom", "fields"]
        )
        if action == "cell":
            row = lines[i].split(",")
            row[rng.randrange(len(row))] = rng.choice(cells)
            lines[i] = ",".join(row)
        elif action == "delete":
            del lines[i]
        elif action == "duplicate":
            lines.insert(i, lines[i])
        elif action == "swap" and i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        elif action == "bom":
            lines[0] = "\ufeff" + lines[0]
        elif action == "fields":
            lines[i] += "," * rng.randint(1, 3)
    return "\n".join(lines) + "\n"


def canonical_json(data: Any) -> str:
    """The plan's JSON text (paci writes canonical, sorted JSON)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"))
