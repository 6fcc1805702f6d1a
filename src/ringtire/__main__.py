"""``python -m ringtire``: the command line (:mod:`ringtire.cli`)."""

from .cli import main

if __name__ == "__main__":  # (a spawned process that imports this module must not run the command line)
    raise SystemExit(main())
