"""Strict reading of a study file: YAML that means one thing, or an error naming its line.

PyYAML's ``safe_load`` accepts several texts that run a study other than the one written:
a key given twice keeps its last value, ``no`` / ``yes`` / ``on`` / ``off`` become booleans
(a case named ``no`` turns into ``False``), and a syntax error says nothing a reader can act
on once Snakemake has caught it. :func:`read_study_yaml` reads a study file as UTF-8 YAML and
refuses, each with a :class:`StudyFileError` naming the file, the line and column and what to
do:

* a file that is not UTF-8 text (a binary file, a spreadsheet, Latin-1 text), or is empty;
* a tab in a line's indentation (YAML forbids it; PyYAML's message does not say so);
* a YAML syntax error (PyYAML's problem, with its line and column);
* a key given twice in one mapping;
* a plain ``yes``, ``no``, ``on`` or ``off`` (YAML 1.1 booleans, YAML 1.2 strings): write
  ``true``/``false`` for a switch, quote it (``'no'``) for a name or a text;
* a file whose top level is not a mapping.

Everything else reads as :func:`yaml.safe_load` reads it; in particular YAML 1.1 number texts
without a dot (``8e8``) stay strings, which :func:`pipeline.config.load.validate_schema` turns
into numbers where the schema asks for one.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from pipeline.config.errors import ConfigError

#: Plain scalars YAML 1.1 reads as booleans and YAML 1.2 as strings: refused (module docstring).
AMBIGUOUS_BOOLEANS = frozenset({"yes", "no", "on", "off"})


class StudyFileError(ConfigError):
    """A study file that cannot be read: file, line and column (1-based) and what to do.

    A :class:`~pipeline.config.errors.ConfigError` (the workflow and the command lines report
    it as one), whose message leads with the place in the file instead of a key path.

    Parameters
    ----------
    file : path
        The study file.
    line, column : int or None
        1-based position of the problem (None: the file as a whole).
    reason : str
        What is wrong and what to do.
    path : str
        Dotted key path of the entry, when one is known (else ``<file>``).
    value : Any
        The offending text, when one is known.
    """

    def __init__(self, file: str | Path, line: int | None, column: int | None, reason: str,
                 path: str = "<file>", value=None):
        super().__init__(path, value, reason)
        self.file = str(file)
        self.line = line
        self.column = column
        where = "" if line is None else f" line {line}" + (
            "" if column is None else f", column {column}")
        ValueError.__init__(self, f"{self.file}{where}: {reason}")


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader refusing duplicate keys and the ambiguous YAML 1.1 booleans."""

    file = "<study>"

    def _key_path(self, node) -> str:
        """Dotted key path of ``node`` (``operating.speeds_rpm[0].name``), "" at the top."""
        return getattr(self, "_paths", {}).get(id(node), "")

    def _name_children(self, node, names) -> None:
        paths = self.__dict__.setdefault("_paths", {})
        parent = self._key_path(node)
        for child, name in names:
            paths[id(child)] = (f"{parent}[{name}]" if isinstance(name, int)
                                else f"{parent}.{name}" if parent else str(name))

    def construct_sequence(self, node, deep=False):
        if isinstance(node, yaml.SequenceNode):
            self._name_children(node, [(child, i) for i, child in enumerate(node.value)])
        return super().construct_sequence(node, deep=deep)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen: dict = {}
            self._name_children(node, [(v, k.value) for k, v in node.value
                                       if isinstance(k, yaml.ScalarNode)])
            for key_node, _value in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":  # `<<:` entries may be overridden
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.get(key)
                except TypeError:  # an unhashable key: SafeLoader's own error follows
                    continue
                if first is not None:
                    mark = key_node.start_mark
                    dotted = ".".join(p for p in (self._key_path(node), str(key)) if p)
                    raise StudyFileError(
                        self.file, mark.line + 1, mark.column + 1,
                        f"key '{dotted}' is given twice in one mapping (first on line "
                        f"{first}); YAML would keep only the last: delete or merge one of them",
                        path=dotted, value=key)
                seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_bool(self, node):
        if node.value.lower() in AMBIGUOUS_BOOLEANS:
            mark = node.start_mark
            raise StudyFileError(
                self.file, mark.line + 1, mark.column + 1,
                f"{node.value!r} is a boolean in YAML 1.1 and a text in YAML 1.2: write "
                f"true or false for a switch, or quote it ('{node.value}') for a name or a text",
                value=node.value)
        return super().construct_yaml_bool(node)


_StrictLoader.add_constructor("tag:yaml.org,2002:bool", _StrictLoader.construct_yaml_bool)
_StrictLoader.add_constructor("tag:yaml.org,2002:map", _StrictLoader.construct_mapping)


def _text(file: Path, data: bytes) -> str:
    """The file's bytes as UTF-8 text, or a :class:`StudyFileError`."""
    if b"\x00" in data:
        raise StudyFileError(file, None, None, "is a binary file, not a YAML text: give the "
                             "study's .yaml file (UTF-8 text)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise StudyFileError(file, line, column, f"byte {data[exc.start]:#04x} is not UTF-8 "
                             "text: save the study file as UTF-8") from None


def _check_indentation(file: Path, text: str) -> None:
    """Refuse a tab in the indentation of any line that holds more than blanks."""
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.lstrip(" \t")
        indent = line[: len(line) - len(stripped)]
        if "\t" in indent and stripped:
            raise StudyFileError(file, number, indent.index("\t") + 1,
                                 "a tab in the indentation: YAML indents with spaces only; "
                                 "replace the tab by spaces")


def parse_study_yaml(text: str, file: str | Path = "<study>") -> dict:
    """Parse the text of a study file strictly (module docstring); ``file`` names it in errors.

    Returns
    -------
    dict
        The study mapping.

    Raises
    ------
    StudyFileError
        An empty text, a tab in an indentation, a syntax error, a duplicate key, an ambiguous
        boolean, or a top level that is not a mapping.
    """
    file = Path(file)
    _check_indentation(file, text)
    loader = _StrictLoader(text)
    loader.file = str(file)
    try:
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = " ".join(p for p in (exc.context, exc.problem) if p)
        began = exc.context_mark
        if began is not None and mark is not None and began.line != mark.line:
            problem += f" (the construct began on line {began.line + 1}, column {began.column + 1})"
        raise StudyFileError(file, mark.line + 1 if mark else None,
                             mark.column + 1 if mark else None,
                             f"YAML syntax: {problem}; fix the file there") from None
    except yaml.YAMLError as exc:
        raise StudyFileError(file, None, None, f"YAML: {exc}") from None
    finally:
        loader.dispose()
    if data is None:
        raise StudyFileError(file, None, None, "the study file is empty: write the study's keys "
                             "(config/README.md), or give another --configfile")
    if not isinstance(data, dict):
        raise StudyFileError(file, 1, 1, f"the top level is a {type(data).__name__}, not a "
                             "mapping of study keys (`key: value` lines)", path="<root>",
                             value=type(data).__name__)
    return data


def read_study_yaml(path: str | Path) -> dict:
    """Read a study file strictly (module docstring).

    Raises
    ------
    StudyFileError
        A missing or unreadable file, or any refusal of :func:`parse_study_yaml`.
    """
    file = Path(path)
    try:
        data = file.read_bytes()
    except FileNotFoundError:
        raise StudyFileError(file, None, None, f"study file not found (in {Path.cwd()}): give "
                             "--configfile PATH of an existing study") from None
    except OSError as exc:
        raise StudyFileError(file, None, None, f"cannot be read ({exc.strerror})") from None
    return parse_study_yaml(_text(file, data), file)
