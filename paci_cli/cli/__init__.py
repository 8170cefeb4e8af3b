"""The command-line interface: one thin module per command over :mod:`paci_cli.api`."""
