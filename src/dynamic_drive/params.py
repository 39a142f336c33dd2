"""Parameter specifications and validation, shared by the nodes and their tests. ROS-free.

A node declares its private parameters as :class:`ParamSpec` s; :func:`validate` turns the raw values (from
the parameter server, a launch file or dynamic_reconfigure) into checked Python values, or raises
:class:`ParameterError` whose message names the parameter, the value and the allowed range.
"""
import math
from dataclasses import dataclass
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence


class ParameterError(ValueError):
    """A parameter value outside its allowed range; the message says which and what is allowed."""


@dataclass(frozen=True)
class ParamSpec:
    """One private parameter: ``~name``, its default, type and allowed range (inclusive unless stated)."""

    name: str
    default: Any
    description: str
    kind: type = float
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    min_exclusive: bool = False
    choices: Optional[Sequence[str]] = None

    def allowed(self) -> str:
        """Human-readable allowed range, for error messages and the README table."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.kind is bool:
            return "true or false"
        if self.kind is str:
            return "a string"
        low = "-inf" if self.minimum is None else repr(self.minimum)
        high = "inf" if self.maximum is None else repr(self.maximum)
        left = "(" if self.min_exclusive or self.minimum is None else "["
        right = ")" if self.maximum is None else "]"
        return f"{left}{low}, {high}{right}"

    def check(self, value: Any) -> Any:
        """Return ``value`` converted to ``kind`` or raise ParameterError."""
        def fail(why: str) -> ParameterError:
            return ParameterError(f"parameter ~{self.name} = {value!r}: {why}; allowed: {self.allowed()}")

        if self.kind is bool:
            if isinstance(value, bool):
                return value
            raise fail("not a boolean")
        if self.kind is str:
            if not isinstance(value, str):
                raise fail("not a string")
            if self.choices is not None and value not in self.choices:
                raise fail("unknown value")
            return value
        if isinstance(value, str):
            # roslaunch's YAML 1.1 reads value="1e-5" (no dot) as a string; accept what parses as a number.
            try:
                value_number = float(value)
            except ValueError:
                raise fail("not a number") from None
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise fail("not a number")
        else:
            value_number = value
        if self.kind is int and value_number != int(value_number):
            raise fail("not an integer")
        number = self.kind(value_number)
        if not math.isfinite(number):
            raise fail("not finite")
        if self.minimum is not None and (number < self.minimum or (self.min_exclusive and number == self.minimum)):
            raise fail("too small")
        if self.maximum is not None and number > self.maximum:
            raise fail("too large")
        return number


def validate(specs: Iterable[ParamSpec], raw: Mapping[str, Any]) -> Dict[str, Any]:
    """Check every spec against ``raw`` (missing names take their default). Unknown names are ignored."""
    return {spec.name: spec.check(raw.get(spec.name, spec.default)) for spec in specs}


def markdown_table(specs: Iterable[ParamSpec]) -> str:
    """The parameters as a markdown table (name, default, allowed, meaning), for the README."""
    rows = ["| parameter | default | allowed | meaning |", "|---|---|---|---|"]
    for spec in specs:
        rows.append(f"| `~{spec.name}` | `{spec.default!r}` | {spec.allowed()} | {spec.description} |")
    return "\n".join(rows)
