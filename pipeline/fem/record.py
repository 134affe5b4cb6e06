"""Exact JSON records of the finite-element model, so that a result file carries its model.

The model stage stores the drive train it assembled (:class:`pipeline.fem.model.DriveTrain`,
with its group damping, slices and bearing matrices) and each mesh's geometry
(:class:`pipeline.fem.mesh_vector.MeshGeometry`) as JSON attributes of the model file; the
``modes`` and ``response`` stages rebuild them from the file alone (issue #12: the model file
is the model). The record is a plain JSON tree:

* a dataclass ``X`` → ``{"__type__": "X", <field>: <record>, ...}`` (only the types of
  :data:`TYPES`, so a record never names arbitrary code);
* a numpy array → ``{"__ndarray__": nested lists, "dtype": "float64" | "int64" | ...}``;
* a tuple → ``{"__tuple__": [...]}`` (frozen dataclasses compare tuples, not lists);
* floats as Python's shortest round-trip repr, so that decoding gives the same bits:
  :func:`from_record` (:func:`to_record` (x)) equals x field by field, and the assembled
  matrices are identical (tests/fem/test_record.py).
"""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import numpy as np

from .distributed_mesh import MeshSlices
from .mesh_vector import MeshGeometry
from .model import BeamElement, Bearing, Disk, DriveTrain, Inertia, Material, Mesh, Node, Shaft

#: the dataclasses a record may hold, by name
TYPES = {cls.__name__: cls for cls in (BeamElement, Bearing, Disk, DriveTrain, Inertia,
                                       Material, Mesh, MeshGeometry, MeshSlices, Node, Shaft)}


class RecordError(ValueError):
    """A record that does not describe a model of :data:`TYPES`."""


def to_record(value: Any) -> Any:
    """The JSON-able record of ``value`` (a dataclass of :data:`TYPES`, array, tuple, list,
    dict with string keys, number, string, bool or None)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        name = type(value).__name__
        if name not in TYPES:
            raise RecordError(f"no record for type {name!r}")
        out = {"__type__": name}
        for f in dataclasses.fields(value):
            out[f.name] = to_record(getattr(value, f.name))
        return out
    if isinstance(value, np.ndarray):
        return {"__ndarray__": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, tuple):
        return {"__tuple__": [to_record(v) for v in value]}
    if isinstance(value, list):
        return [to_record(v) for v in value]
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise RecordError("dict keys of a record must be strings")
        return {k: to_record(v) for k, v in value.items()}
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if value is None or isinstance(value, str):
        return value
    raise RecordError(f"no record for a value of type {type(value).__name__}")


def from_record(record: Any) -> Any:
    """The value of a record written by :func:`to_record`."""
    if isinstance(record, list):
        return [from_record(v) for v in record]
    if not isinstance(record, dict):
        return record
    if "__ndarray__" in record:
        return np.array(record["__ndarray__"], dtype=record["dtype"])
    if "__tuple__" in record:
        return tuple(from_record(v) for v in record["__tuple__"])
    if "__type__" in record:
        name = record["__type__"]
        if name not in TYPES:
            raise RecordError(f"unknown type {name!r} in a model record")
        cls = TYPES[name]
        fields = {f.name for f in dataclasses.fields(cls)}
        given = {k: from_record(v) for k, v in record.items() if k != "__type__"}
        if set(given) - fields:
            raise RecordError(f"{name}: unknown fields {sorted(set(given) - fields)}")
        return cls(**given)
    return {k: from_record(v) for k, v in record.items()}


def dumps(value: Any) -> str:
    """Compact JSON text of the record of ``value``."""
    return json.dumps(to_record(value), separators=(",", ":"), allow_nan=False)


def loads(text: str) -> Any:
    """The value of JSON text written by :func:`dumps`."""
    return from_record(json.loads(text))
