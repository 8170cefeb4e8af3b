"""Open-loop streams to a physical robot: what to send, checked before anything is sent."""
