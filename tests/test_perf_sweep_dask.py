"""The Dask executor's chunks and settings: every job once, in order; the user's config intact."""

from __future__ import annotations

import dask
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.sweep.executors import (
    CHUNK_LARGEST,
    LOCAL_CLUSTER_CONFIG,
    DaskCluster,
    chunks,
    execute_chunk,
)


@settings(max_examples=200, deadline=None)
@given(jobs=st.integers(0, 3000), workers=st.integers(0, 64))
def test_chunks_hold_every_job_once_in_order_and_shrink(jobs: int, workers: int) -> None:
    items = list(range(jobs))
    parts = chunks(items, workers)  # type: ignore[arg-type]
    assert [job for part in parts for job in part] == items
    sizes = [len(part) for part in parts]
    assert all(1 <= size <= CHUNK_LARGEST for size in sizes)
    assert sizes == sorted(sizes, reverse=True)  # large first, single jobs last
    if jobs:
        assert sizes[-1] == 1


def test_the_paper_campaign_goes_in_few_tasks_and_ends_in_single_executions() -> None:
    sizes = [len(part) for part in chunks(list(range(900)), 2)]  # type: ignore[arg-type]
    assert len(sizes) < 900 // 8
    assert sizes[-2 * 4 :] == [1] * 8  # the last few tasks balance the two workers


def test_an_empty_chunk_list_runs_nothing() -> None:
    assert chunks([], 2) == []
    assert execute_chunk([]) == []


@pytest.mark.slow
def test_the_local_cluster_settings_stay_inside_the_command() -> None:
    import distributed  # noqa: F401  (registers Dask's defaults)

    keys = list(LOCAL_CLUSTER_CONFIG)
    before = {key: dask.config.get(key, None) for key in keys}
    seen: list[object] = []

    DaskCluster(local_workers=1).run([], seen.append)

    assert seen == []
    assert {key: dask.config.get(key, None) for key in keys} == before
