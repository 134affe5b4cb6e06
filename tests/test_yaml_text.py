"""Strict reading of study files (pipeline/config/yaml_text.py), in-process.

Kind: closed-form checks of the reader's refusals: each bad text must raise a StudyFileError
(a ConfigError) naming the file, the exact 1-based line and column and what to do; each good
text must read as ``yaml.safe_load`` reads it (exact equality).
"""

from __future__ import annotations

import pytest
import yaml

from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.config.yaml_text import StudyFileError, parse_study_yaml, read_study_yaml


def _refusal(text: str) -> StudyFileError:
    with pytest.raises(StudyFileError) as info:
        parse_study_yaml(text, "study.yaml")
    assert isinstance(info.value, ConfigError)
    return info.value


def test_default_study_reads_as_safe_load():
    """Second method: the default study reads exactly as PyYAML's safe_load reads it."""
    expected = yaml.safe_load(DEFAULT_CONFIG_PATH.read_text(encoding="utf-8"))
    assert read_study_yaml(DEFAULT_CONFIG_PATH) == expected
    assert load_yaml(DEFAULT_CONFIG_PATH) == expected


def test_yaml11_number_texts_stay_strings():
    """``8e8`` (no dot) is a YAML 1.1 string, converted later by validate_schema; dotted
    exponents are floats; true/false are booleans."""
    data = parse_study_yaml("a: 8e8\nb: 8.0e+8\nc: true\nd: False\ne: 'no'\n")
    assert data == {"a": "8e8", "b": 8.0e8, "c": True, "d": False, "e": "no"}


def test_duplicate_key_names_both_lines():
    error = _refusal("gears:\n  wheel:\n    teeth: 40\n    teeth: 41\n")
    assert (error.line, error.column) == (4, 5)
    assert "key 'gears.wheel.teeth' is given twice" in str(error)
    assert error.path == "gears.wheel.teeth"
    assert "first on line 3" in str(error)
    assert str(error).startswith("study.yaml line 4, column 5: ")


def test_duplicate_top_level_key():
    error = _refusal("operating: {}\nsolver: {}\noperating: {}\n")
    assert (error.line, error.column) == (3, 1)


def test_same_key_in_two_mappings_is_no_duplicate():
    assert parse_study_yaml("a: {x: 1}\nb: {x: 2}\n") == {"a": {"x": 1}, "b": {"x": 2}}


def test_merge_key_override_is_no_duplicate():
    """A YAML merge (``<<: *anchor``) may be overridden by an explicit key."""
    data = parse_study_yaml("base: &b {x: 1, y: 2}\ncase:\n  <<: *b\n  x: 3\n")
    assert data["case"] == {"x": 3, "y": 2}


@pytest.mark.parametrize("word", ["no", "yes", "on", "off", "No", "YES", "Off"])
def test_ambiguous_boolean_is_refused(word):
    error = _refusal(f"cases:\n  {word}: {{}}\n")
    assert (error.line, error.column) == (2, 3)
    assert f"quote it ('{word}')" in str(error)
    error = _refusal(f"study:\n  name: {word}\n")
    assert (error.line, error.column) == (2, 9)


def test_quoted_ambiguous_word_is_a_string():
    assert parse_study_yaml("cases:\n  'no': {}\nname: \"yes\"\n") == {"cases": {"no": {}},
                                                                     "name": "yes"}


def test_tab_in_indentation():
    error = _refusal("gears:\n\twheel: 1\n")
    assert (error.line, error.column) == (2, 1)
    assert "tab" in str(error)
    error = _refusal("gears:\n  \twheel: 1\n")
    assert (error.line, error.column) == (2, 3)


def test_tab_inside_a_value_is_allowed():
    assert parse_study_yaml("a: 'x\ty'\n") == {"a": "x\ty"}


def test_syntax_error_has_line_and_column():
    error = _refusal("a: 1\nb: [1, 2\nc: 3\n")
    assert error.line == 3 and error.column is not None
    assert str(error).startswith("study.yaml line 3, column ")
    assert "YAML syntax" in str(error)
    error = _refusal("a: 1\n b: 2\n")
    assert error.line == 2


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "---\n"])
def test_empty_file(text):
    error = _refusal(text)
    assert "the study file is empty" in str(error)
    assert error.line is None


@pytest.mark.parametrize("text,kind", [("- a\n- b\n", "list"), ("42\n", "int"),
                                       ("just text\n", "str")])
def test_top_level_must_be_a_mapping(text, kind):
    assert f"the top level is a {kind}" in str(_refusal(text))


def test_binary_file(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_bytes(b"PK\x03\x04\x00\x00binary")
    with pytest.raises(StudyFileError, match="is a binary file"):
        read_study_yaml(path)


def test_non_utf8_file_names_the_byte(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_bytes(b"study:\n  name: caf" + "é\n".encode("latin-1"))
    with pytest.raises(StudyFileError) as info:
        read_study_yaml(path)
    assert (info.value.line, info.value.column) == (2, 12)
    assert "byte 0xe9 is not UTF-8" in str(info.value)


def test_utf8_bom_is_accepted(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_bytes(b"\xef\xbb\xbfa: 1\n")
    assert read_study_yaml(path) == {"a": 1}


def test_missing_file_says_what_to_do(tmp_path):
    with pytest.raises(StudyFileError) as info:
        read_study_yaml(tmp_path / "nope.yaml")
    assert "study file not found" in str(info.value)
    assert "give --configfile PATH" in str(info.value)
