"""The package's error types for what a user can cause, shared by every layer that checks input.

The command line maps them to exit codes (cli.py): ``ConfigError`` and
``DataError`` to 2 (bad input), a failed run to 1, ``Interrupted`` to
128 + the signal number (130 for Ctrl-C, 143 for SIGTERM).
"""


class ConfigError(ValueError):
    """Input that cannot be run: the message lists every problem, one per line."""


class DataError(ValueError):
    """Input data that cannot be analysed; the message names the file."""


class Interrupted(Exception):
    """The run was stopped by a signal after writing a checkpoint it can resume from."""

    def __init__(self, signum: int, message: str):
        super().__init__(message)
        self.signum = signum


class OutputError(OSError):
    """A result or checkpoint could not be written (full disk, permissions); nothing partial is left."""
