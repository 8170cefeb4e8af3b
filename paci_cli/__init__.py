"""paci: reactive behaviour intelligence for collaborative robot cells."""

__version__ = "0.1.0"
