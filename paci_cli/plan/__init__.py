"""The compiled plan: its model, and reading and writing plan files."""
