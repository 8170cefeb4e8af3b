"""Tuning studies: Optuna searches a space of parameters, the sweep's executions judge them."""
