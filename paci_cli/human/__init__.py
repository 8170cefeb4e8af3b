"""The human: trace files, their synthesis, and the emulated sensor."""
