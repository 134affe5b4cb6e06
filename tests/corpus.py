"""The corpus of bad inputs (``tests/bad_inputs/<group>/<name>.yaml``): reading, applying, and
running every entry through Snakemake in one process.

An entry is a small YAML file: what a user did wrong (a comment line), the change to the default
study that does it, and the message expected. Keys of an entry:

``expect`` (required)
    ``path``: the key path the :class:`~pipeline.config.errors.ConfigError` (or the warning)
    names, exactly; ``reason``: a text the reason contains (a list: every text);
    ``warning: true`` when the input is accepted with a named warning instead of refused.
``set``
    dotted key paths of the default study (``tests/support.default_config``; list indices as
    numbers, ``operating.speeds_rpm.0.stop``) and the value to put there;
``shift``
    dotted key paths of numbers and the amount to add;
``scale``
    dotted key paths of numbers and the factor to multiply them by;
``delete``
    dotted key paths to remove (from every case as well when written ``cases.*.meshes.bevel``);
``rename``
    dotted key path → the new last key;
``files``
    extra files of the study folder: name → text, or name → ``{linear_table: {teeth, torques,
    points}}`` (an STE table of ``tests/support.linear_table``);
``replace``
    ``[old, new]`` pairs applied to the default study's *text* (the first occurrence of each
    ``old``, which must occur): the YAML pitfalls of a real file (a duplicate key, a tab);
``text``
    the study file's whole text instead of the default study; ``hex``: its bytes in
    hexadecimal (a binary file).

The change is applied in that order: ``delete``, ``rename``, ``set``, ``shift``, ``scale``.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from support import DEFAULT_CONFIG, SNAKEFILE, default_config, linear_table, write_yaml

CORPUS_DIR = Path(__file__).resolve().parent / "bad_inputs"

_KEYS = {"expect", "set", "shift", "scale", "delete", "rename", "files", "replace", "text",
         "hex"}


@dataclass(frozen=True)
class BadInput:
    """One entry of the corpus."""

    name: str                 # <group>/<file stem>
    path: str                 # expected key path
    reasons: tuple[str, ...]  # texts the reason contains
    warning: bool             # accepted with a warning (True) or refused (False)
    entry: dict               # the whole entry


def load_corpus(folder: Path = CORPUS_DIR) -> list[BadInput]:
    """Every entry of the corpus, sorted by name; a malformed entry raises at collection."""
    cases = []
    for file in sorted(folder.glob("*/*.yaml")):
        entry = yaml.safe_load(file.read_text(encoding="utf-8"))
        name = f"{file.parent.name}/{file.stem}"
        unknown = set(entry) - _KEYS
        if unknown or "expect" not in entry:
            raise ValueError(f"corpus entry {name}: unknown keys {sorted(unknown)} or no expect")
        expect = entry["expect"]
        reasons = expect["reason"]
        reasons = (reasons,) if isinstance(reasons, str) else tuple(reasons)
        cases.append(BadInput(name, str(expect["path"]), reasons,
                              bool(expect.get("warning", False)), entry))
    return cases


def _parts(dotted: str) -> list:
    return [int(p) if p.lstrip("-").isdigit() else p for p in str(dotted).split(".")]


def _targets(cfg: Any, parts: list, wild: bool = False):
    """(container, last key) pairs a dotted path names. ``*`` matches every key of a mapping;
    below a ``*``, a case without the rest of the path is skipped."""
    head, rest = parts[0], parts[1:]
    if head == "*":
        keys, wild = list(cfg), True
    elif wild and (head not in cfg if isinstance(cfg, dict) else head >= len(cfg)):
        return []
    else:
        keys = [head]
    if not rest:
        return [(cfg, key) for key in keys]
    return [t for key in keys if isinstance(cfg[key], dict | list)
            for t in _targets(cfg[key], rest, wild)]


def apply_entry(entry: dict, folder: Path) -> Path:
    """Write the entry's study (and its files) into ``folder``; return the study file."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, content in (entry.get("files") or {}).items():
        if isinstance(content, dict) and "linear_table" in content:
            spec = content["linear_table"]
            linear_table(folder / name, spec["teeth"], spec["torques"],
                         points=spec.get("points", 48))
        else:
            (folder / name).write_text(content, encoding="utf-8")
    study = folder / "study.yaml"
    if "hex" in entry:
        study.write_bytes(bytes.fromhex(entry["hex"]))
        return study
    if "text" in entry:
        study.write_text(entry["text"], encoding="utf-8")
        return study
    if "replace" in entry:
        text = DEFAULT_CONFIG.read_text(encoding="utf-8")
        for old, new in entry["replace"]:
            if old not in text:
                raise ValueError(f"corpus entry: {old!r} is not in the default study's text")
            text = text.replace(old, new, 1)
        study.write_text(text, encoding="utf-8")
        return study
    cfg = default_config()
    for dotted in entry.get("delete") or []:
        for container, key in _targets(cfg, _parts(dotted)):
            if isinstance(container, dict):
                container.pop(key, None)
            else:
                del container[key]
    for dotted, new in (entry.get("rename") or {}).items():
        for container, key in _targets(cfg, _parts(dotted)):
            container[new] = container.pop(key)
    for op in ("set", "shift", "scale"):
        for dotted, value in (entry.get(op) or {}).items():
            for container, key in _targets(cfg, _parts(dotted)):
                if op == "set" and isinstance(container, list) and key == len(container):
                    container.append(copy.deepcopy(value))   # one past the end: appended
                elif op == "set":
                    container[key] = copy.deepcopy(value)
                elif op == "shift":
                    container[key] += value
                else:
                    container[key] *= value
    write_yaml(cfg, study)
    return study


#: Run in a fresh interpreter by :func:`run_through_snakemake`: Snakemake's command line,
#: in-process, once per folder (the interpreter, Snakemake and the pipeline load once: about
#: 0.3 s per entry instead of 3 s for a process each).
_BATCH = r"""
import contextlib, io, json, os, sys
from snakemake.cli import main
jobs = json.loads(sys.stdin.read())
out = []
for folder, args in jobs:
    os.chdir(folder)
    sys.argv = ["snakemake", *args]  # the workflow profile reads the command line from here
    err, std = io.StringIO(), io.StringIO()
    code = 0
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std):
        try:
            main(args)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
        except BaseException as exc:  # reported, never hidden
            code = -1
            err.write(f"UNHANDLED {type(exc).__name__}: {exc}")
    out.append({"code": code, "stderr": err.getvalue(), "stdout": std.getvalue()})
sys.__stdout__.write(json.dumps(out))
"""


def run_through_snakemake(jobs: list[tuple[Path, list[str]]]) -> list[dict]:
    """Run Snakemake's command line for each (folder, extra args) in one fresh interpreter.

    Every run gets ``-s Snakefile --cores 1`` first. Returns per job the exit code and the text
    written to standard error and standard output.
    """
    payload = [(str(folder), ["-s", str(SNAKEFILE), "--cores", "1", *args])
               for folder, args in jobs]
    result = subprocess.run([sys.executable, "-c", _BATCH], input=json.dumps(payload),
                            capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise AssertionError(f"the batch of Snakemake runs failed:\n{result.stderr[-4000:]}")
    return json.loads(result.stdout)
