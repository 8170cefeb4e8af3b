"""Who owns a RUNNING trial: a gone process of this host leaves an orphan to re-run."""

from __future__ import annotations

import subprocess
import sys

from paci_cli.tune.storage import is_orphan, owner, storage_url


def test_a_gone_process_of_this_host_leaves_an_orphan():
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait(timeout=60)
    gone = {**owner(), "pid": process.pid, "start": 1}
    assert is_orphan(gone)


def test_a_live_process_or_another_host_keeps_its_trial():
    live = subprocess.Popen(
        [sys.executable, "-c", "import sys; sys.stdin.read()"], stdin=subprocess.PIPE
    )
    try:
        from paci_cli.tune.storage import _start_time

        record = {**owner(), "pid": live.pid, "start": _start_time(live.pid)}
        assert not is_orphan(record)
        assert is_orphan({**record, "start": -1})  # the pid was reused by another process
        assert not is_orphan({**record, "host": "another-host"})
        assert not is_orphan(None) and not is_orphan({"host": owner()["host"]})
    finally:
        live.stdin.close()
        live.wait(timeout=60)


def test_this_process_owns_what_an_earlier_call_in_it_left():
    assert is_orphan(owner())


def test_a_file_path_is_a_sqlite_url_and_a_url_stays_as_given():
    assert storage_url("out/tune.db") == "sqlite:///out/tune.db"
    assert storage_url("postgresql://u@h/db") == "postgresql://u@h/db"


def test_a_storage_that_cannot_be_opened_is_one_located_sentence(tmp_path):
    import pytest

    from paci_cli.errors import UserError
    from paci_cli.tune.storage import load_study, open_storage

    with pytest.raises(UserError) as err:
        open_storage("nosuchdialect://somewhere/db")
    d = err.value.diagnostics[0]
    assert (d.file, d.code) == ("--study", "tune-study")
    assert "cannot open the study storage" in d.message
    with pytest.raises(UserError, match="no folder"):
        open_storage(str(tmp_path / "missing" / "t.db"))
    with pytest.raises(UserError, match="no such database file"):
        load_study(str(tmp_path / "none.db"), "tune")
