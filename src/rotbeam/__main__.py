"""``python -m rotbeam`` runs the command line."""

from .cli import main

main()
