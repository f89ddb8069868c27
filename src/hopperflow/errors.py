"""The package's error types for bad input, shared by every layer that checks input."""


class ConfigError(ValueError):
    """Input that cannot be run: the message lists every problem, one per line."""
