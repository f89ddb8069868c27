"""Reading YAML as users write it: one loader for every YAML text the package reads.

PyYAML follows YAML 1.1, where a float needs a dot: ``1e-2``, ``5.53e5``
and ``1E3`` come back as strings, and a config that says ``rate: 1e-2`` is
refused as "must be a number".  ``Loader`` resolves floats as YAML 1.2
does (any decimal with a fraction or an exponent, ``.inf``, ``.nan``), and
refuses a mapping that repeats a key (YAML 1.1 lets the last one win
silently, so a doubled ``rate:`` would run the wrong point).  Everything
else is PyYAML's safe loader.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from .errors import ConfigError

# YAML 1.2 core schema floats (plus 1.1's underscores, which PyYAML accepts in numbers)
_FLOAT = re.compile(r"""^(?:
    [-+]?(?:[0-9][0-9_]*)?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
  | [-+]?[0-9][0-9_]*\.(?:[eE][-+]?[0-9]+)?
  | [-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
  | [-+]?\.(?:inf|Inf|INF)
  | \.(?:nan|NaN|NAN)
)$""", re.X)
_FLOAT_TAG = "tag:yaml.org,2002:float"


class Loader(yaml.SafeLoader):
    """Safe loading with YAML 1.2 floats and no repeated keys."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.get(key)
                except TypeError:  # an unhashable key: PyYAML reports it itself
                    continue
                if first is not None:
                    raise yaml.constructor.ConstructorError(
                        "while reading a mapping", node.start_mark,
                        f"the key {key!r} appears twice (first on line {first + 1})", key_node.start_mark)
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


# the resolvers are a class-level dict shared with SafeLoader: copy before changing ours
Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != _FLOAT_TAG]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
Loader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+0123456789."))


def is_float_text(text: str) -> bool:
    """Whether ``text`` is a float as YAML 1.2 writes one (``1e-2`` and ``5.53e5`` are)."""
    return bool(_FLOAT.match(text))


def loads(text: str, what: str = "YAML text"):
    """Parse ``text``; ``ConfigError`` naming ``what`` and the line if it is not valid YAML."""
    try:
        return yaml.load(text, Loader=Loader)  # noqa: S506 -- Loader is a SafeLoader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f", line {mark.line + 1} column {mark.column + 1}" if mark is not None else ""
        raise ConfigError(f"{what}{where}: not valid YAML: {exc.problem or exc.context}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{what}: not valid YAML: {' '.join(str(exc).split())}") from None


def load_file(path, what: str = "config file", allow_empty: bool = False):
    """Parse the YAML file at ``path``; refuses a missing, unreadable or (unless allowed) empty file."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"{what} {path} does not exist") from None
    except IsADirectoryError:
        raise ConfigError(f"{what} {path} is a directory, not a YAML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{what} {path} cannot be read: {exc}") from None
    data = loads(text, f"{what} {path}")
    if data is None and not allow_empty:
        raise ConfigError(f"{what} {path} is empty (write at least one section, e.g. 'driving: {{rate: 1e-3}}')")
    return data
