"""The offline module: Task → Plan (plan every segment, connect, time-parameterise)."""
