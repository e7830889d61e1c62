"""The shapes of every JSON file the project reads back, in one place: the sidecar of an output
set (:data:`SIDECAR`, and each command's own fields, :func:`sidecar`), its run record
(:data:`RUN_RECORD`) and a cache entry of :mod:`replicate.parallel` (:data:`CACHE_RECORD`).

They are JSON Schemas (draft 2020-12, checked by the ``jsonschema`` library); :func:`problem`
gives what is wrong with a value as one line (the first error, at its JSON path), or "".
A record is checked before any of its fields is used, so a missing key, a wrong type or a
wrong shape is one line naming the file (exit status 2), never a KeyError or TypeError later.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from typing import Any

#: Schema of the run record (:data:`replicate.output.RUN_SCHEMA`).
RUN_SCHEMA_ID = "replicate.run/1"

NUMBER: dict[str, Any] = {"type": "number"}
INTEGER: dict[str, Any] = {"type": "integer"}
STRING: dict[str, Any] = {"type": "string"}
BOOLEAN: dict[str, Any] = {"type": "boolean"}
OBJECT: dict[str, Any] = {"type": "object"}
ARRAY: dict[str, Any] = {"type": "array"}
HEX64: dict[str, Any] = {"type": "string", "pattern": "^[0-9a-f]{64}$"}


def nullable(schema: Mapping[str, Any]) -> dict[str, Any]:
    """``schema`` or JSON null (a value that may be missing: ``None`` in the record)."""
    return {"anyOf": [dict(schema), {"type": "null"}]}


def array(items: Mapping[str, Any], min_items: int = 0) -> dict[str, Any]:
    """A list whose every element has the shape ``items``."""
    return {"type": "array", "items": dict(items), "minItems": min_items}


def obj(optional: Mapping[str, Any] | None = None, /, **required: Any) -> dict[str, Any]:
    """An object with the keys ``required`` (each of its shape) and, if present, those of
    ``optional``; other keys are allowed (the record holds more than its readers use)."""
    props = {**(optional or {}), **required}
    return {"type": "object", "required": list(required), "properties": props}


def mapping(values: Mapping[str, Any]) -> dict[str, Any]:
    """An object whose every value has the shape ``values`` (keys free)."""
    return {"type": "object", "additionalProperties": dict(values)}


#: A path relative to the output root, inside it: not absolute, no ``..`` component.
RELATIVE_PATH: dict[str, Any] = {"type": "string", "minLength": 1,
                                 "pattern": r"^(?!/)(?!(.*/)?\.\.(/|$))[^\x00\\]+$"}

#: The physical parameters a command records (``Params.as_dict``), as its plot reads them.
PARAMETERS_RECORD: dict[str, Any] = obj(kappa=NUMBER, lambda0=NUMBER, d0=NUMBER,
                                        coat_area=NUMBER, model=STRING)

#: What the machinery reads of every sidecar (:func:`replicate.output.load`): the files of the
#: set and their digests; the provenance and configuration are typed where present.
SIDECAR: dict[str, Any] = obj(
    {"replicate_version": STRING, "python": STRING, "libraries": mapping(STRING),
     "figure": STRING, "alias": STRING, "description": STRING, "accuracy": STRING,
     "config": obj({"quick": BOOLEAN, "model": STRING,
                    "solver": obj({"tol": NUMBER})}),
     "warnings": array(STRING)},
    outputs=mapping(RELATIVE_PATH), digests=mapping(HEX64))

#: The configuration every command's sidecar records (``RunConfig.as_dict``).
CONFIG: dict[str, Any] = obj(model=STRING, quick=BOOLEAN, solver=obj(tol=NUMBER))

#: The run record ``data/<name>.run.json`` (:mod:`replicate.output`).
RUN_RECORD: dict[str, Any] = obj(
    {"measured": {"type": "object", "propertyNames": {"pattern": "^/"}},  # JSON pointers
     "columns": mapping(mapping(ARRAY))},
    schema={"const": RUN_SCHEMA_ID}, name=STRING, sidecar_sha256=HEX64)

#: A cache entry of :mod:`replicate.parallel` (its result's shape is the caller's check).
CACHE_RECORD: dict[str, Any] = obj({"name": STRING}, key=STRING, digest=HEX64, result=OBJECT)


def sidecar(fields: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The schema of a command's sidecar: :data:`SIDECAR`, its configuration, and the
    command's own ``fields`` (key -> shape: what its plot and final line read)."""
    return {"allOf": [SIDECAR, obj(config=CONFIG, **dict(fields or {}))]}


@lru_cache(maxsize=64)
def _validator(key: str):
    import json

    from jsonschema import Draft202012Validator

    schema = json.loads(key)
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def _where(error) -> str:
    return "$" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in error.absolute_path)


def _say(error) -> str:
    """One short line for a schema error (the value itself is never printed: it may be
    large)."""
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        return f"{_where(error)} has no key {missing[0]!r}" if missing else _where(error)
    if error.validator == "type":
        return (f"{_where(error)} is {type(error.instance).__name__}, not "
                f"{error.validator_value}")
    if error.validator in ("pattern", "const", "minLength", "minItems"):
        return f"{_where(error)} is not an allowed value ({error.validator})"
    if error.validator in ("anyOf", "allOf"):
        deeper = sorted(error.context, key=lambda e: -len(e.absolute_path))
        return _say(deeper[0]) if deeper else f"{_where(error)} has the wrong shape"
    return f"{_where(error)} fails its check ({error.validator})"


def problem(value: Any, schema: Mapping[str, Any]) -> str:
    """What is wrong with ``value`` under ``schema``, as one line ("" if nothing)."""
    import json

    from jsonschema.exceptions import best_match

    validator = _validator(json.dumps(schema, sort_keys=True))
    error = best_match(validator.iter_errors(value))
    return "" if error is None else _say(error)


__all__ = ["SIDECAR", "CONFIG", "PARAMETERS_RECORD", "RUN_RECORD", "CACHE_RECORD",
           "RELATIVE_PATH", "NUMBER", "INTEGER", "STRING", "BOOLEAN", "OBJECT", "ARRAY", "HEX64",
           "nullable", "array", "obj", "mapping", "sidecar", "problem"]
