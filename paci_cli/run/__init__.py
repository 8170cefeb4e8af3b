"""The online module: execute a plan against the sensed human, switching controllers by cost."""
