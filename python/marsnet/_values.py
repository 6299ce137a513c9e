"""Python values as scenario overrides (``--set KEY=VALUE``): a TOML literal each."""

import json
import math
from typing import Any, List, Mapping, Optional


def toml_literal(value: Any) -> str:
    """``value`` as the TOML literal ``--set`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {toml_literal(v)}" for k, v in value.items()) + "}"
    if hasattr(value, "item"):  # a NumPy scalar
        return toml_literal(value.item())
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scenario value")


def overrides(set: Optional[Mapping[str, Any]]) -> List[str]:
    """``{"probe.beta_kg_m2": 12}`` as ``["probe.beta_kg_m2=12"]``, in the mapping's order."""
    if set is None:
        return []
    if isinstance(set, str) or not isinstance(set, Mapping):
        raise TypeError('set must be a mapping of scenario keys to values, e.g. {"mc.seed": 7}')
    return [f"{key}={toml_literal(value)}" for key, value in set.items()]

