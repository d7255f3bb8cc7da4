"""evcalc: from the requirements of an electric vehicle to a powertrain that meets them.

The public API (:mod:`evcalc.api`, documented in docs/api.md)::

    import evcalc

    design = evcalc.size("specs/city-car.toml")      # the whole design, with its findings
    us06 = evcalc.cycle("specs/city-car.toml", "us06")
    rows = evcalc.check_batch("specs/city-car.toml", {"battery.parallel": [28, 30, 32]})
    rows = evcalc.sweep("specs/city-car.toml", {"battery.parallel": "24:40:2"}, fix_sized=True)

The names are loaded when first used, so that ``import evcalc`` (and the command line, which
imports it) stays quick.
"""

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

if TYPE_CHECKING:
    from evcalc.api import Rows, check, check_batch, cycle, load_spec, size, sweep
    from evcalc.design import Design
    from evcalc.errors import EvcalcError, InputError, UsageError
    from evcalc.findings import Finding
    from evcalc.spec import Spec

_NAMES = {
    "Rows": "evcalc.api",
    "check": "evcalc.api",
    "check_batch": "evcalc.api",
    "cycle": "evcalc.api",
    "load_spec": "evcalc.api",
    "size": "evcalc.api",
    "sweep": "evcalc.api",
    "Design": "evcalc.design",
    "Finding": "evcalc.findings",
    "Spec": "evcalc.spec",
    "EvcalcError": "evcalc.errors",
    "InputError": "evcalc.errors",
    "UsageError": "evcalc.errors",
}

__all__ = [
    "Design",
    "EvcalcError",
    "Finding",
    "InputError",
    "Rows",
    "Spec",
    "UsageError",
    "__version__",
    "check",
    "check_batch",
    "cycle",
    "load_spec",
    "size",
    "sweep",
]


def __getattr__(name: str) -> Any:
    """The public names, imported when first asked for (PEP 562)."""
    module = _NAMES.get(name)
    if module is None:
        raise AttributeError(f"module 'evcalc' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
