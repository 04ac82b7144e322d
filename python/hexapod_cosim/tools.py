"""The project's Rust commands the package runs (``can-bridge``, ``hexapod-scene``)."""

from __future__ import annotations

import os
from pathlib import Path

from .errors import ConfigError

REPO = Path(__file__).resolve().parents[2]


def rust_binary(name: str, env: str, build: str) -> Path:
    """The command ``name``: ``$env`` if set, else the repository's release build; a missing one
    is a :class:`ConfigError` that says how to build it (``build``)."""
    path = Path(os.environ.get(env) or REPO / "target" / "release" / name)
    if not path.is_file():
        raise ConfigError(f"the command {path} is missing: build it with `{build}` or point ${env} at it")
    return path
