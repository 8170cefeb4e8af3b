"""Predicted human motion (issue 19): predictor plugins, swept capsules, prediction error.

A predictor (one module per kind: ``none``, ``constant_velocity``, ``kalman``) folds in the
sensor's samples and forecasts each body part's capsule; :mod:`.swept` turns a forecast over a
horizon into the capsules the online module measures against, :mod:`.tracking` scores the
forecasts against later samples, :mod:`.separation` is what the loop asks. Other packages add
predictors through the ``paci.predictors`` entry-point group.
"""

from __future__ import annotations

from paci_cli.human.prediction.base import Predictor, PredictorFactory
from paci_cli.registry import Registry


def _accept(name: str, value: PredictorFactory) -> str | None:
    if not callable(value) or getattr(value, "kind", None) != name:
        return f"the entry point is named {name!r} but the predictor's kind is " + repr(
            getattr(value, "kind", None)
        )
    if not isinstance(getattr(value, "uncertain", None), bool):
        return f"predictor {name!r} must say whether it is uncertain (a bool 'uncertain')"
    return None


PREDICTORS: Registry[PredictorFactory] = Registry("predictor", "paci.predictors", _accept)


def _register_builtins() -> None:
    from paci_cli.human.prediction import constant_velocity, kalman, none

    for module in (none, constant_velocity, kalman):
        cls = module.Predictor
        PREDICTORS.register(cls.kind, cls, cls.__doc__ or "")


_register_builtins()


def create(kind: str, noise: float) -> Predictor:
    """A fresh predictor of a registered kind for a source of ±``noise`` [m]; KeyError if none."""
    predictor = PREDICTORS.get(kind)(noise)
    if not isinstance(predictor, Predictor):
        raise TypeError(f"predictor {kind!r} does not satisfy the Predictor protocol")
    return predictor


__all__ = ["PREDICTORS", "Predictor", "PredictorFactory", "create"]
