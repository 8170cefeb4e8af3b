"""Start-up pays only for what a command uses: compile loads no plotting, cluster or robot link."""

from __future__ import annotations

import subprocess
import sys

from tests.conftest import EXAMPLES, ROOT


def test_compile_imports_no_plotting_cluster_or_rosbridge_library(tmp_path):
    task = EXAMPLES / "customization_a.yaml"
    code = (
        "import sys\n"
        "from paci_cli.cli.app import app\n"
        "try:\n"
        f"    app(['compile', {str(task)!r}, '-o', {str(tmp_path / 'a.plan.json')!r}, '-q'])\n"
        "except SystemExit as e:\n"
        "    assert e.code in (0, None), e.code\n"
        "heavy = ('matplotlib', 'plotly', 'dask', 'distributed', 'roslibpy', 'ompl')\n"
        "loaded = [m for m in heavy if m in sys.modules]\n"
        "assert not loaded, loaded\n"
        "assert 'toppra' in sys.modules  # it did retime\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)
    assert (tmp_path / "a.plan.json").is_file()
