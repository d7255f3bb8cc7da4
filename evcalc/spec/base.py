"""What every table of the spec shares: the model's settings and the quantity types most
tables use. [SI]"""

from typing import Annotated

from pydantic import BaseModel, ConfigDict

from evcalc.validation import Q

Mass = Annotated[float, Q("mass", gt=0)]
Length = Annotated[float, Q("length", gt=0)]
Speed = Annotated[float, Q("speed", gt=0)]


class Table(BaseModel):
    """A table of the spec: unknown keys are errors, and a validated table is frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)
