"""``[catalogue]``: the user's catalogue files, merged with the built-in catalogue (paths
relative to the spec)."""

from typing import Annotated

from pydantic import Field

from evcalc.spec.base import Table


class CatalogueFiles(Table):
    motors: list[Annotated[str, Field(min_length=1)]] = []
    cells: list[Annotated[str, Field(min_length=1)]] = []
