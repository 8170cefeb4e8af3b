"""Connection segments (paper §4): join a segment's end to the next one's explicit start."""

from __future__ import annotations

from paci_cli.techniques.contract import PlannedSegment, SegmentJob
from paci_cli.techniques.services import finish, free_path


def plan_connection(job: SegmentJob) -> PlannedSegment:
    """Plan like ``user_defined`` from where the arm is to the next segment's start."""
    path = free_path(job, job.start, job.targets[0], ("start",))
    return finish(job, path, ("start",))
