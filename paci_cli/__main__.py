"""``python -m paci_cli`` runs the CLI."""

from paci_cli.cli.app import main

main()
