"""A cold compile loads only what it uses, and what it loads instead gives the same numbers."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def _fresh(code: str) -> Any:
    """Run ``code`` in a fresh interpreter; it prints one JSON object as its last line."""
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_spline_without_scipy_linalg_is_scipys_cubic_spline_bit_for_bit() -> None:
    out = _fresh(
        """
        import json, sys
        import numpy as np
        from paci_cli.kin.spline import CubicPath
        rng = np.random.default_rng(7)
        cases = []
        for n in (2, 4, 5, 17, 60):
            s = np.concatenate([[0.0], np.cumsum(rng.uniform(1e-3, 0.5, n - 1))])
            cases.append((s, rng.normal(0.0, 1.0, (n, 6))))
        ours = [[CubicPath(s, w)(s + 0.01, k) for k in (0, 1, 2)] for s, w in cases]
        before = "scipy.linalg" in sys.modules
        from scipy.interpolate import CubicSpline
        same = all(
            np.array_equal(o[k], sp(s + 0.01))
            for (s, w), o in zip(cases, ours)
            for k, sp in enumerate(
                [CubicSpline(s, w), CubicSpline(s, w).derivative(), CubicSpline(s, w).derivative(2)]
            )
        )
        import scipy.linalg
        works = float(scipy.linalg.solve_banded((1, 1), np.ones((3, 3)) * [[0], [4], [1]], np.ones(3))[0])
        print(json.dumps({"linalg_before": before, "same": same, "works": works}))
        """
    )
    assert out["linalg_before"] is False
    assert out["same"] is True
    assert 0.0 < float(out["works"]) < 1.0  # scipy.linalg still imports and solves afterwards


def test_compile_does_not_import_plotting_or_scipy_linalg(tmp_path: Path) -> None:
    plan = tmp_path / "a.plan.json"
    out = _fresh(
        f"""
        import json, sys
        from pathlib import Path
        from paci_cli.api import compile_task
        compile_task(Path({str(ROOT / "examples" / "customization_a.yaml")!r}), Path({str(plan)!r}))
        heavy = ("scipy.linalg", "scipy.interpolate", "scipy.stats", "matplotlib", "plotly", "dask")
        print(json.dumps(sorted(m for m in heavy if m in sys.modules)))
        """
    )
    assert out == []
    assert plan.is_file()
