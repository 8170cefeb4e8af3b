"""Shared vocabulary of paci's file formats: value types every layer above may use.

Imports nothing of paci but :mod:`paci_cli.errors` and :mod:`paci_cli.registry`, so the task
models, the techniques, the behaviours, the plan and the online loop can all share it without
import circles.
"""
