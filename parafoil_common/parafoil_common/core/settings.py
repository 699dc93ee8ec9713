"""Settings dataclasses as the single home of every default, range and description.

A field declared with ``setting(...)`` carries its description, its valid range or choices and
whether it may change in flight. The nodes declare their ROS parameters from these fields
(``parafoil_common.ros_interface.declare_settings``), the YAML parameter files are tested
against them, and campaign overrides are checked with the same ``check_value``.
"""
import dataclasses
import math

NONE_AS_NAN = "none_as_nan"   # metadata key: a float | None field travels as NaN (= None) in ROS


class SettingsError(ValueError):
    """A setting value outside its declared type, range or choices."""


def setting(default=dataclasses.MISSING, description="", low=None, high=None, choices=None, in_flight=False,
            allow_nan=False, none_as_nan=False, default_factory=dataclasses.MISSING):
    """A dataclass field with its description, range [low, high] or choices, and whether a running
    node applies a change (in_flight) or refuses it (read-only)."""
    meta = {"description": description, "low": low, "high": high, "choices": tuple(choices) if choices else None,
            "in_flight": in_flight, "allow_nan": allow_nan or none_as_nan, NONE_AS_NAN: none_as_nan}
    if default_factory is not dataclasses.MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def described_fields(cls):
    """The fields of a settings dataclass that carry a description (those that become parameters)."""
    return [f for f in dataclasses.fields(cls) if f.metadata.get("description")]


def check_value(f: dataclasses.Field, value, name=None):
    """The value, converted (int -> float where the default is a float), or SettingsError."""
    name = name or f.name
    meta = f.metadata
    default = f.default if f.default is not dataclasses.MISSING else None
    if meta.get(NONE_AS_NAN) and value is None:
        return None
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise SettingsError(f"parameter '{name}' must be bool (got {value!r})")
        return value
    if isinstance(default, float) or meta.get(NONE_AS_NAN):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SettingsError(f"parameter '{name}' must be float (got {value!r})")
        value = float(value)
        if math.isnan(value) and meta.get("allow_nan"):
            return None if meta.get(NONE_AS_NAN) else value
        if not math.isfinite(value):
            raise SettingsError(f"parameter '{name}' must be finite (got {value})")
    elif isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise SettingsError(f"parameter '{name}' must be int (got {value!r})")
    elif isinstance(default, str) and not isinstance(value, str):
        raise SettingsError(f"parameter '{name}' must be str (got {value!r})")
    low, high = meta.get("low"), meta.get("high")
    if low is not None and not isinstance(value, str) and not (low <= value <= high):
        raise SettingsError(f"parameter '{name}' = {value} is out of range [{low}, {high}]")
    choices = meta.get("choices")
    if choices and value not in choices:
        raise SettingsError(f"parameter '{name}' = {value!r} is not one of {list(choices)}")
    return value


def settings_from_dict(cls, values: dict, base=None, where=""):
    """A settings object from overrides (campaign files): unknown names and bad values are errors."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(values) - set(fields)
    if unknown:
        raise SettingsError(f"{where}unknown {cls.__name__} fields {sorted(unknown)} (known: {sorted(fields)})")
    checked = {k: (check_value(fields[k], v, where + k) if fields[k].metadata.get("description") else v)
               for k, v in values.items()}
    return dataclasses.replace(base, **checked) if base is not None else cls(**checked)
