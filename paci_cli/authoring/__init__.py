"""Guided authoring of task files: paci new, paci edit, paci segments."""
