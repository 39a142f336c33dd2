"""Parameters, each declared once: a field of a frozen config dataclass next to the core that uses it. ROS-free.

::

    @dataclass(frozen=True)
    class ControlConfig:
        gain: float = param(0.2, "thesis mode: ...", 0.0, 5.0, min_exclusive=True)

The field is the declaration: its name is the node's ``~name``, its default the default, its annotation the
type, and :func:`param` adds the meaning and the allowed range. Everything else derives from it: the
:class:`ParamSpec` list (:func:`specs`), the node's ``~param`` reading and validation (:func:`load`), the
README's parameter tables (:func:`markdown_table`), and the checks of launch files, ``cfg/*.cfg`` and
``config/*.yaml`` against it (tests). A bad value raises :class:`ParameterError`, whose message names the
parameter, the value and the allowed range.

A field whose default is a config dataclass (:func:`group`) contributes that dataclass's parameters, with a
name prefix. A field made without :func:`param` or :func:`group` is no parameter (e.g. a start pose set in code).
"""
import dataclasses
import math
import typing
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Type, TypeVar

_PARAM = "dynamic_drive.param"
_GROUP = "dynamic_drive.group"
Config = TypeVar("Config")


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


@dataclass(frozen=True)
class _Declared:
    description: str
    minimum: Optional[float]
    maximum: Optional[float]
    min_exclusive: bool
    choices: Optional[Sequence[str]]


def param(default: Any, description: str, minimum: Optional[float] = None, maximum: Optional[float] = None, *,
          min_exclusive: bool = False, choices: Optional[Sequence[str]] = None) -> Any:
    """A config field that is a parameter: its default, meaning (with units) and allowed range."""
    declared = _Declared(description, minimum, maximum, min_exclusive, None if choices is None else tuple(choices))
    return dataclasses.field(default=default, metadata={_PARAM: declared})


def group(config_class: type, prefix: str = "") -> Any:
    """A config field holding another config dataclass, whose parameters are named ``prefix + name``."""
    return dataclasses.field(default_factory=config_class, metadata={_GROUP: prefix})


def _typed_fields(config_class: type) -> List[Tuple[dataclasses.Field, type]]:
    hints = typing.get_type_hints(config_class)
    return [(f, hints[f.name]) for f in dataclasses.fields(config_class)]


def _spec(f: dataclasses.Field, kind: type, prefix: str) -> ParamSpec:
    d = f.metadata[_PARAM]
    return ParamSpec(prefix + f.name, f.default, d.description, kind, d.minimum, d.maximum, d.min_exclusive,
                     d.choices)


def specs(config_class: type, prefix: str = "") -> List[ParamSpec]:
    """The parameters of a config dataclass (and of its groups), in declaration order."""
    found: List[ParamSpec] = []
    for f, kind in _typed_fields(config_class):
        if _GROUP in f.metadata:
            found.extend(specs(kind, prefix + f.metadata[_GROUP]))
        elif _PARAM in f.metadata:
            found.append(_spec(f, kind, prefix))
    return found


def load(config_class: Type[Config], raw: Mapping[str, Any], prefix: str = "") -> Config:
    """A validated config from ``raw`` ({parameter name: value}; a missing name takes its default, an unknown
    one is ignored). Raises ParameterError naming the first bad parameter."""
    values: Dict[str, Any] = {}
    for f, kind in _typed_fields(config_class):
        if _GROUP in f.metadata:
            values[f.name] = load(kind, raw, prefix + f.metadata[_GROUP])
        elif _PARAM in f.metadata:
            spec = _spec(f, kind, prefix)
            values[f.name] = spec.check(raw.get(spec.name, spec.default))
    return config_class(**values)


def replace(config: Config, **changes: Any) -> Config:
    """``config`` with ``changes`` to its parameters (its groups' by their prefixed names), each validated:
    ParameterError on a bad value or an unknown name, and ``config`` itself is never changed."""
    return _replace(config, changes, "")


def _replace(config: Config, changes: Mapping[str, Any], prefix: str) -> Config:
    own = {prefix + f.name: (f.name, _spec(f, kind, prefix)) for f, kind in _typed_fields(type(config))
           if _PARAM in f.metadata}
    groups = [(f.name, prefix + f.metadata[_GROUP], {spec.name for spec in specs(kind, prefix + f.metadata[_GROUP])})
              for f, kind in _typed_fields(type(config)) if _GROUP in f.metadata]
    claimed = set(own).union(*(names for _, _, names in groups))
    unknown = sorted(set(changes) - claimed)
    if unknown:
        raise ParameterError("unknown parameter(s): " + ", ".join(unknown))
    checked = {own[name][0]: own[name][1].check(value) for name, value in changes.items() if name in own}
    for field_name, group_prefix, names in groups:
        mine = {name: value for name, value in changes.items() if name in names}
        if mine:
            checked[field_name] = _replace(getattr(config, field_name), mine, group_prefix)
    return dataclasses.replace(config, **checked)  # type: ignore[type-var]


def flat_values(config: Config, prefix: str = "") -> Dict[str, Any]:
    """{parameter name: value} of a config and its groups, in declaration order."""
    values: Dict[str, Any] = {}
    for f, _ in _typed_fields(type(config)):
        if _GROUP in f.metadata:
            values.update(flat_values(getattr(config, f.name), prefix + f.metadata[_GROUP]))
        elif _PARAM in f.metadata:
            values[prefix + f.name] = getattr(config, f.name)
    return values


def assign(configs: Sequence[Config], assignments: Sequence[str]) -> List[Config]:
    """``configs`` with ``NAME=VALUE`` texts applied (a command line's ``--param``), each to the config that
    declares NAME (booleans as true/false). Raises ParameterError naming a bad text, name or value."""
    result = list(configs)
    owner = {spec.name: index for index, config in enumerate(configs) for spec in specs(type(config))}
    kinds = {spec.name: spec.kind for config in configs for spec in specs(type(config))}
    for text in assignments:
        name, equals, value = text.partition("=")
        name = name.strip().lstrip("~")
        if not equals or not name:
            raise ParameterError(f"{text!r}: expected NAME=VALUE")
        if name not in owner:
            raise ParameterError(f"unknown parameter ~{name}; known: " + ", ".join(sorted(owner)))
        converted: Any = value.strip()
        if kinds[name] is bool and converted.lower() in ("true", "false", "1", "0"):
            converted = converted.lower() in ("true", "1")
        index = owner[name]
        result[index] = replace(result[index], **{name: converted})
    return result


def markdown_table(parameters: Sequence[ParamSpec]) -> str:
    """The parameters as a markdown table (name, default, allowed, meaning), for the README."""
    rows = ["| parameter | default | allowed | meaning |", "|---|---|---|---|"]
    for spec in parameters:
        default = "`{}`".format(str(spec.default).lower() if spec.kind is bool else repr(spec.default))
        meaning = spec.description.replace("|", "\\|")   # a bare | would end the cell
        rows.append(f"| `~{spec.name}` | {default} | {spec.allowed()} | {meaning} |")
    return "\n".join(rows)
