"""The common shape of every technique's ``plan:`` block."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, NamedTuple

from paci_cli.formats.common import StrictModel
from paci_cli.formats.targets import AnyTarget

if TYPE_CHECKING:
    from paci_cli.techniques.contract import PlannedSegment, SegmentJob


class TargetRef(NamedTuple):
    """A target of a plan block and its field path inside that block."""

    path: tuple[str | int, ...]
    target: AnyTarget


class TechniqueSpec(StrictModel):
    """Base of the ``plan:`` models; ``technique`` is the discriminator."""

    technique: str
    moves: ClassVar[bool] = True
    """False for techniques that keep the arm still (tool operations)."""

    @classmethod
    def kind_name(cls) -> str:
        """The ``technique`` value of this model."""
        annotation = cls.model_fields["technique"].annotation
        return str(annotation.__args__[0])  # type: ignore[union-attr]

    def start_target(self) -> AnyTarget | None:
        """The explicit start, or ``None`` for ``previous``."""
        return None

    def targets(self) -> list[TargetRef]:
        """Every goal and waypoint, in the order the arm reaches them."""
        return []

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """Plan the segment (the compiler calls this; heavy imports go inside).

        Raises:
            SegmentFailed: the segment cannot be planned.
        """
        raise NotImplementedError
