"""JSON text of the reports: deterministic, the same data giving the same bytes."""


def to_json(data: object) -> str:
    """Deterministic JSON text (stable key order, no NaN or Infinity)."""
    import json  # here: the text report, which also uses the modules that call this, needs none

    return json.dumps(data, indent=2, allow_nan=False) + "\n"
