"""Where a sweep's executions run: this process, a local process pool, or a Dask cluster."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Protocol

from paci_cli.sweep.execution import Job, Scenario, execute

RowCallback = Callable[[dict[str, Any]], None]


class Executor(Protocol):
    """Runs jobs and calls ``on_row`` with each result as soon as it is done."""

    def run(self, jobs: Sequence[Job], on_row: RowCallback) -> None:
        """Run every job (results in completion order)."""
        ...


class InProcess:
    """One worker: this process."""

    def run(self, jobs: Sequence[Job], on_row: RowCallback) -> None:
        """Run the jobs one after the other."""
        for job in jobs:
            on_row(execute(job))


class ProcessPool:
    """A local pool of worker processes (forked, so the libraries are imported only once).

    Every job carries its own seed, so the rows do not depend on which worker ran what.
    """

    def __init__(self, workers: int) -> None:
        self.workers = workers

    def run(self, jobs: Sequence[Job], on_row: RowCallback) -> None:
        """Run the jobs on the pool, keeping at most 4 per worker queued."""
        from paci_cli.run.replanning import warm_up
        from paci_cli.sweep.execution import prepare

        warm_up()  # import and load before forking: workers start warm
        for scenario in {job.scenario for job in jobs}:
            prepare(scenario)
        context = multiprocessing.get_context("fork")
        pending = list(jobs)[::-1]
        with ProcessPoolExecutor(max_workers=self.workers, mp_context=context) as pool:
            running: set[Future[dict[str, Any]]] = set()
            try:
                while pending or running:
                    while pending and len(running) < 4 * self.workers:
                        running.add(pool.submit(execute, pending.pop()))
                    done, running = wait(running, return_when=FIRST_COMPLETED)
                    for future in done:
                        on_row(future.result())
            except BaseException:
                for future in running:
                    future.cancel()
                raise


class DaskCluster:
    """A Dask distributed cluster: an existing scheduler, or a LocalCluster started here.

    Workers of a remote scheduler need paci installed and the plan file reachable at the
    same path.
    """

    def __init__(self, address: str | None = None, local_workers: int | None = None) -> None:
        if (address is None) == (local_workers is None):
            raise ValueError("give a scheduler address or a number of local workers")
        self.address = address
        self.local_workers = local_workers

    def run(self, jobs: Sequence[Job], on_row: RowCallback) -> None:
        """Warm every worker, submit the jobs in guided chunks; collect rows as they complete.

        A worker imports the libraries and loads the plan once (:func:`warm`, run on every
        worker before the first job). A LocalCluster's workers are forked from this process
        after it has done so, as the process pool's are, so they start warm (spawned workers
        took ~7 s under load to import the planning libraries again). Every Dask task costs
        ~5-8 ms of CPU across scheduler, client and worker (measured on this 2-core machine),
        so the jobs go in few, large chunks first and single jobs last (:func:`chunks`).
        """
        import dask
        from distributed import Client, LocalCluster, as_completed

        scenarios = list(dict.fromkeys(job.scenario for job in jobs))
        cluster = None
        if self.local_workers is not None:
            warm(scenarios)
            with dask.config.set(LOCAL_CLUSTER_CONFIG):
                cluster = LocalCluster(
                    n_workers=self.local_workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # the scheduler's HTTP routes (health, metrics) on a free local port: no
                    # clash with a dashboard already on Dask's default 8787
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                )
        client = Client(cluster if cluster is not None else self.address)
        try:
            if self.local_workers is not None:
                client.wait_for_workers(self.local_workers)
            client.run(warm, scenarios)
            threads = sum(client.nthreads().values())
            futures = client.map(execute_chunk, chunks(jobs, threads), pure=False)
            for future in as_completed(futures):
                for row in future.result():
                    on_row(row)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.multiprocessing-method": "fork",
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "10s",
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.work-stealing": False,
}
"""A LocalCluster's settings (only while the command starts it): workers forked warm; no
statistical profiler sampling the executions' stacks every 10 ms; the event-loop health check
(20 ms), the memory monitors of workers and nannies (100 ms) and the system monitor (500 ms)
slowed down; no work stealing (the scheduler queues the tasks and hands them out as workers
free up, so there is nothing to steal). Measured on an idle LocalCluster of 2 workers: 53 ms
of CPU per second with Dask's defaults, 12 ms with these."""

CHUNK_LARGEST = 16
"""Most executions in one Dask task (an execution of the paper's campaign is ~30-80 ms of CPU,
so a chunk is at most ~1 s of a worker's time)."""

CHUNK_SHARE = 4
"""A chunk holds at most 1/CHUNK_SHARE of each worker's share of the jobs not yet chunked."""


def warm(scenarios: Sequence[Scenario]) -> None:
    """Import the planning libraries and load the scenarios' plans in this worker process."""
    from paci_cli.run.replanning import warm_up
    from paci_cli.sweep.execution import prepare

    warm_up()
    for scenario in scenarios:
        prepare(scenario)


def chunks(jobs: Sequence[Job], workers: int) -> list[list[Job]]:
    """The jobs in order, in chunks that shrink towards the end (guided self-scheduling).

    Each chunk takes 1/:data:`CHUNK_SHARE` of a worker's share of the jobs left (at most
    :data:`CHUNK_LARGEST`, at least one): few tasks while there is plenty of work, single
    executions at the end, so no worker waits long for another's last chunk.

    Args:
        jobs: the jobs, in submission order.
        workers: the threads that run them (>= 1).
    """
    items = list(jobs)
    out: list[list[Job]] = []
    start = 0
    while start < len(items):
        left = len(items) - start
        size = max(1, min(CHUNK_LARGEST, left // (CHUNK_SHARE * max(1, workers))))
        out.append(items[start : start + size])
        start += size
    return out


def execute_chunk(jobs: Sequence[Job]) -> list[dict[str, Any]]:
    """Run a chunk of jobs one after the other (one Dask task); their rows in order."""
    return [execute(job) for job in jobs]
