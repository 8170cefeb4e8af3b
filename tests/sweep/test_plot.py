"""The sweep's figure: the same summary gives the same PNG and SVG bytes, drawn once each."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import pytest

from paci_cli.sweep.plot import plot_sweep

SUMMARY = """point,d,R,completed,failsafe,other,mean_time,ci95_low,ci95_high,few
0,0.02,0.05,6,0,0,12.5,11.9,13.1,False
1,0.02,0.15,3,3,0,14.2,13.0,15.0,True
2,0.06,0.05,6,0,0,11.0,10.5,11.6,False
3,0.06,0.15,0,6,0,nan,nan,nan,True
"""


def _summary() -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(SUMMARY)))


def test_the_same_summary_gives_the_same_files(tmp_path: Path) -> None:
    first = plot_sweep(_summary(), tmp_path / "a" / "execution_time", "A: transfer")
    second = plot_sweep(_summary(), tmp_path / "b" / "execution_time", "A: transfer")
    assert [p.suffix for p in first] == [".png", ".svg"]
    for one, other in zip(first, second, strict=True):
        assert one.read_bytes() == other.read_bytes()
    assert b'id="' in first[1].read_bytes()  # the SVG's ids are derived, not random


def test_each_file_is_drawn_once(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from matplotlib.figure import Figure

    draws: list[str] = []
    original = Figure.draw

    def counting(self: Figure, renderer: object) -> None:
        draws.append(type(renderer).__name__)
        original(self, renderer)

    monkeypatch.setattr(Figure, "draw", counting)
    plot_sweep(_summary(), tmp_path / "execution_time", "A: transfer")
    assert len(draws) == 2  # the PNG and the SVG: no extra draw after the layout is done
