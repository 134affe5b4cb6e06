"""The error and the warning of a study configuration: key path, value and reason.

Every check of the configuration (schema, plausibility, semantic checks, stages reading a slice)
raises one type, :class:`ConfigError`, so the command line and the workflow report it as one
line naming the key; an input that can be run but looks like a mistake (a unit, most often)
gives a :class:`ConfigWarning` of the same form. :func:`nearest` names the allowed names
closest to a misspelt one (the "did you mean" of the messages).
"""

from __future__ import annotations

import difflib
import json
from collections.abc import Iterable
from dataclasses import dataclass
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

    Attributes
    ----------
    warnings : tuple of ConfigWarning
        The warnings found before the error (set by
        :func:`pipeline.study.cases.prepare_study`): a value that only looked unusual may be
        the cause of the error (a shaft diameter in centimetres, refused as a rigid-body mode of
        the bearings), so they are printed with it.
    """

    def __init__(self, path: str, value: Any, reason: str, case: str | None = None):
        self.path = path
        self.value = value
        self.reason = reason
        self.case = case
        self.warnings: tuple[ConfigWarning, ...] = ()
        super().__init__(_message(path, value, reason, case))


@dataclass(frozen=True)
class ConfigWarning:
    """A study configuration that runs but probably is not what the user meant.

    Attributes
    ----------
    path : str
        Dotted key path of the entry, for example ``gears.spur_pinion.face_width``.
    value : Any
        The value given.
    reason : str
        Why it looks wrong, with the value that would fit.
    case : str, optional
        Name of the case whose merged configuration holds the value (None: the base study).
    """

    path: str
    value: Any
    reason: str
    case: str | None = None

    def __str__(self) -> str:
        return _message(self.path, self.value, self.reason, self.case)


def nearest(name: str, choices: Iterable[str], n: int = 2) -> str:
    """The "did you mean" phrase for a misspelt ``name``: the closest of ``choices``
    (:class:`difflib.SequenceMatcher` ratio ≥ 0.6, case-insensitive; a second one only when
    about as close, ratio within 0.05 of the best), or ``""`` when none is close.

    >>> nearest("face_widht", ["face_width", "module"])
    "did you mean 'face_width'?"
    """
    lowered = {str(c).lower(): str(c) for c in choices}
    found = difflib.get_close_matches(str(name).lower(), list(lowered), n=n, cutoff=0.6)
    if not found:
        return ""
    ratio = [difflib.SequenceMatcher(None, str(name).lower(), f).ratio() for f in found]
    found = [f for f, r in zip(found, ratio, strict=True) if r >= ratio[0] - 0.05]
    return "did you mean " + " or ".join(f"'{lowered[f]}'" for f in found) + "?"


def _message(path: str, value: Any, reason: str, case: str | None) -> str:
    where = f" (case '{case}')" if case else ""
    return f"config key '{path}'{where} = {_short_repr(value)}: {reason}"


def _short_repr(value: Any, limit: int = 120) -> str:
    text = json.dumps(value, sort_keys=True, default=str) if not isinstance(value, str) else repr(
        value
    )
    return text if len(text) <= limit else text[: limit - 3] + "..."
