"""The error of a study configuration that cannot be run: key path, value and reason.

Every check of the configuration (schema, semantic checks, stages reading a slice) raises this
one type, so the command line and the workflow report it as one line naming the key.
"""

from __future__ import annotations

import json
from typing import Any


class ConfigError(ValueError):
    """A study configuration that cannot be run.

    Parameters
    ----------
    path : str
        Dotted key path of the offending entry, for example ``meshes.spur.driver``.
    value : Any
        The offending value.
    reason : str
        Why it is refused.
    case : str, optional
        Name of the case whose merged configuration failed.
    """

    def __init__(self, path: str, value: Any, reason: str, case: str | None = None):
        self.path = path
        self.value = value
        self.reason = reason
        self.case = case
        where = f" (case '{case}')" if case else ""
        shown = _short_repr(value)
        super().__init__(f"config key '{path}'{where} = {shown}: {reason}")


def _short_repr(value: Any, limit: int = 120) -> str:
    text = json.dumps(value, sort_keys=True, default=str) if not isinstance(value, str) else repr(
        value
    )
    return text if len(text) <= limit else text[: limit - 3] + "..."
