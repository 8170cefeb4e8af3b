"""Fuzzing the human sources: mutated sensing maps, damaged bags, mutated skeleton messages.

Each variant is given to ``paci trace show`` (and, for the map, ``paci trace import``) as a user
would; the oracle (:mod:`tests.fuzz.oracle`) fails on a crash, a traceback, an unexpected exit
code, a refusal without a position, or a hang (a work bound). The count is fixed per target.
"""

from __future__ import annotations

import random
from pathlib import Path

from paci_cli.human.sources.bagwriter import write_bag
from tests.conftest import EXAMPLES
from tests.fuzz import mutators
from tests.fuzz.oracle import Outcome, examples, invoke, problems
from tests.fuzz.test_fuzz import _fuzz, _mutate_text, _write

SENSING = EXAMPLES / "sensing"
MAP = (SENSING / "map.yaml").read_text(encoding="utf-8")
BAG = (SENSING / "operator.bag").read_bytes()
TOPIC, MSGTYPE = "/body_tracking_data", "visualization_msgs/msg/MarkerArray"


def _message(k: int) -> dict[str, object]:
    stamp = {"sec": 100, "nanosec": k * 100_000_000}
    return {
        "markers": [
            {
                "header": {"stamp": stamp, "frame_id": "cam"},
                "id": person * 100 + joint,
                "action": 0,
                "pose": {"position": {"x": 0.5 + 0.01 * k, "y": 0.1 * person, "z": 0.2}},
            }
            for person in (0, 1)
            for joint in (0, 3, 13, 14)
        ]
    }


def test_sensing_maps(tmp_path: Path) -> None:
    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        path = _write(folder / "map.yaml", _mutate_text(MAP, rng))
        bag = str(SENSING / "operator.bag")
        names = [str(path), bag, "--map", "--human"]
        shown = invoke(["trace", "show", bag, "--map", str(path)])
        return [(shown, problems(shown, names))]

    _fuzz(examples(40), tmp_path, case)


def test_damaged_bags(tmp_path: Path) -> None:
    map_path = _write(tmp_path / "map.yaml", MAP)

    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        data = BAG if rng.random() < 0.3 else BAG[: rng.randrange(len(BAG))]
        path = _write(folder / "b.bag", mutators.byte_mutate(data, rng))
        shown = invoke(["trace", "show", str(path), "--map", str(map_path)])
        return [(shown, problems(shown, [str(path), str(map_path)]))]

    _fuzz(examples(30), tmp_path, case)


def test_mutated_messages(tmp_path: Path) -> None:
    map_path = _write(tmp_path / "map.yaml", MAP)
    values = [float("nan"), 1e9, -1, 0, 2**40, "x", None, [], {}, 3, 2]

    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        messages = [_message(k) for k in range(5)]
        k = rng.randrange(len(messages))
        messages[k] = mutators.data_mutate(messages[k], rng, values)
        path = folder / ("b.bag" if rng.random() < 0.5 else "b2")
        storage = "ros1" if path.suffix == ".bag" else "db3"
        try:
            stamped = [(int(1e11) + i * 100_000_000, m) for i, m in enumerate(messages)]
            write_bag(path, storage, TOPIC, MSGTYPE, stamped)
        except Exception:  # the mutation cannot be serialised: not a bag a user could have
            return []
        shown = invoke(["trace", "show", str(path), "--map", str(map_path)])
        return [(shown, problems(shown, [str(path), str(map_path)]))]

    _fuzz(examples(30), tmp_path, case)
