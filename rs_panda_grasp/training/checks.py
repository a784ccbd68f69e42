"""Value checks of config keys: each returns None when a value is fine, else what was expected."""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from typing import Any

import yaml

from rs_panda_grasp.rewards import yaml_number_hint

Check = Callable[[Any], "str | None"]


def is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def integer(minimum: int | None = None) -> Check:
    def check(v: Any) -> str | None:
        if isinstance(v, bool) or not isinstance(v, int):
            return "an integer"
        if minimum is not None and v < minimum:
            return f"an integer >= {minimum}"
        return None

    return check


def number(minimum: float | None = None, exclusive: bool = False) -> Check:
    def check(v: Any) -> str | None:
        if not is_number(v):
            return "a number"
        if minimum is not None and (v <= minimum if exclusive else v < minimum):
            return f"a number {'>' if exclusive else '>='} {minimum}"
        return None

    return check


def positive() -> Check:
    return number(0.0, exclusive=True)


def boolean(v: Any) -> str | None:
    return None if isinstance(v, bool) else "true or false"


def fraction(v: Any) -> str | None:
    """A discount or averaging weight: in [0, 1]."""
    return None if is_number(v) and 0.0 <= v <= 1.0 else "a number in [0, 1]"


#: Torch devices SB3 accepts by name ("auto": CUDA when there is one).
TORCH_DEVICE = re.compile(r"auto|cpu|mps|cuda(:\d+)?")


def torch_device(v: Any) -> str | None:
    return None if isinstance(v, str) and TORCH_DEVICE.fullmatch(v) else "a torch device: auto, cpu, cuda, cuda:N or mps"


def device_problem(device: str) -> str | None:
    """Why a valid device name cannot train on this machine, or None. SB3 quietly trains on the CPU when
    CUDA is missing while stage.yaml still says cuda, so the config check refuses it; ``auto`` and ``cpu``
    always pass (torch is imported only for the others)."""
    if device in ("auto", "cpu"):
        return None
    import torch

    if device == "mps":
        available = torch.backends.mps.is_available()
        return None if available else "'mps' is not available here (torch.backends.mps.is_available() is False); use cpu or auto"
    if not torch.cuda.is_available():
        return f"{device!r} is not available here (torch.cuda.is_available() is False); use cpu or auto"
    index, count = int(device.partition(":")[2] or 0), torch.cuda.device_count()
    if index >= count:
        return f"{device!r} is not available here (torch.cuda.device_count() is {count}); use cuda:0 to cuda:{count - 1}, cpu or auto"
    return None


def choice(options: tuple[str, ...]) -> Check:
    return lambda v: None if v in options else f"one of {', '.join(options)}"


def optional(check: Check) -> Check:
    def wrapped(v: Any) -> str | None:
        if v is None:
            return None
        problem = check(v)
        return None if problem is None else f"{problem} or null"

    return wrapped


def layers(v: Any) -> str | None:
    ok = isinstance(v, list) and all(isinstance(n, int) and not isinstance(n, bool) and n > 0 for n in v)
    return None if ok else "a list of positive integers (layer sizes)"


def mapping(v: Any) -> str | None:
    return None if isinstance(v, dict) else "a mapping"


def string(v: Any) -> str | None:
    return None if isinstance(v, str) and v else "a non-empty string"


def probability(v: Any) -> str | None:
    return None if is_number(v) and 0.0 <= v <= 1.0 else "a probability in [0, 1]"


def squash(v: Any) -> str | None:
    return None if v is True or v is False or v == "env" else "true, false or 'env'"


def auto_or_positive(v: Any) -> str | None:
    if isinstance(v, str) and (v == "auto" or re.fullmatch(r"auto_[0-9.eE+-]+", v)):
        return None
    return None if is_number(v) and v > 0 else "'auto', 'auto_<initial value>' or a positive number"


def auto_or_number(v: Any) -> str | None:
    return None if v == "auto" or is_number(v) else "'auto' or a number"


#: ScriptedGrasp fields that pretraining sets itself (a teacher must be stateless and hold q0's hand rotation).
TEACHER_FIXED = ("stateless", "hold_rotation")


def teacher(v: Any) -> str | None:
    """A mapping of numeric ScriptedGrasp fields (names and types checked against the dataclass)."""
    import dataclasses

    from rs_panda_grasp.scripted import ScriptedGrasp

    if not isinstance(v, Mapping):
        return "a mapping of ScriptedGrasp options"
    fields = {f.name: f for f in dataclasses.fields(ScriptedGrasp) if f.name not in TEACHER_FIXED}
    for key, value in v.items():
        if key not in fields:
            return f"ScriptedGrasp options (unknown {key!r}; valid: {', '.join(fields)})"
        default = getattr(ScriptedGrasp, key)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                return f"true or false for teacher.{key} (got {value!r})"
        elif not is_number(value):
            return f"a number for teacher.{key} (got {value!r})"
    try:
        ScriptedGrasp(**v)
    except ValueError as error:  # a value out of range, named by ScriptedGrasp.option_problem
        return f"teacher options in range ({error})"
    return None


def type_problem(value: Any, check: Check) -> str | None:
    """``check``'s verdict as a message: what was expected and what was given (with a YAML hint)."""
    problem = check(value)
    if problem is None:
        return None
    hint = yaml_number_hint(value)
    if isinstance(value, Mapping) and "(got " in problem:  # the problem names the entry: not the whole mapping again
        return f"expected {problem}"
    return f"expected {problem}, got {type(value).__name__} {value!r}{hint}"


class UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping (PyYAML keeps the last silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"key {key!r} is given twice in one mapping",
                                                        key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)
