"""paci: reactive behaviour intelligence for collaborative robot cells."""

__version__ = "0.2.0"
"""The one place the version is written (packaging reads it: pyproject's dynamic version)."""
