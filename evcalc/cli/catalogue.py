"""``evcalc motors``, ``evcalc cells`` and ``evcalc supercaps``: the catalogues, listed,
filtered and shown.

Thin typer commands: only typer (and the standard library) at module level; each command
imports the catalogue loader and the report when it runs.
"""

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from evcalc.cli.io import reported_errors
from evcalc.cli.options import CatalogueOpt, FormatOpt, JsonOpt, OutputOpt
from evcalc.report.formats import Renderer, Report, choose_format

if TYPE_CHECKING:
    from evcalc.catalogue.loader import Catalogue
    from evcalc.report.sheet import Printer

__all__ = ["cells_app", "motors_app", "supercaps_app"]

motors_app = typer.Typer(rich_markup_mode=None, no_args_is_help=True)
cells_app = typer.Typer(rich_markup_mode=None, no_args_is_help=True)
supercaps_app = typer.Typer(rich_markup_mode=None, no_args_is_help=True)

IdArg = Annotated[str, typer.Argument(help="The catalogue id.", metavar="ID", show_default=False)]


_Render = Callable[["Printer"], None]


def _load(files: Sequence[Path] | None) -> "Catalogue":
    from evcalc.catalogue.loader import load_catalogue

    return load_catalogue(files or ())


def _quantity(option: str, text: str | None, kind: str) -> float | None:
    """An option's quantity ("60 kW", "48 V") in SI; a bad one is a usage error."""
    if text is None:
        return None
    from evcalc.errors import UsageError
    from evcalc.units import UnitError, parse_quantity

    try:
        return parse_quantity(text, kind, text=True)
    except UnitError as exc:
        raise UsageError(f'{option}: given "{text}"; {exc}') from None


def _emit(
    renderer: Renderer, output: Path | None, json_text: Callable[[], str], render: _Render
) -> None:
    """Write the tables or the JSON to stdout or, atomically, to ``output``."""
    from evcalc.cli.io import print_report

    print_report(renderer, Report(json=json_text, sheet=render, width=120), output)


@motors_app.command("list")
def list_motors(
    catalogue: CatalogueOpt = None,
    min_power: Annotated[
        str | None,
        typer.Option(help='Only motors with at least this peak power ("50 kW"; W if no unit).'),
    ] = None,
    max_power: Annotated[
        str | None,
        typer.Option(help='Only motors with at most this peak power ("2 kW"; W if no unit).'),
    ] = None,
    voltage: Annotated[
        str | None,
        typer.Option(help='Only motors whose supply range contains this voltage ("48 V").'),
    ] = None,
    motor_type: Annotated[
        str | None,
        typer.Option("--type", help="Only motors of this type: bldc, pmsm, induction, brushed-dc."),
    ] = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The motors, one row each (with --json: every field of every entry).

    Example: evcalc motors list --min-power "10 kW" --max-power "60 kW" --voltage "96 V"
    """
    with reported_errors():
        renderer = choose_format(output_format, as_json)
        from evcalc.catalogue.models import MOTOR_TYPES
        from evcalc.errors import UsageError
        from evcalc.report.catalogue import catalogue_json, render_motors

        if motor_type is not None and motor_type.lower() not in MOTOR_TYPES:
            raise UsageError(f'--type: given "{motor_type}"; expected {", ".join(MOTOR_TYPES)}')
        low = _quantity("--min-power", min_power, "power")
        high = _quantity("--max-power", max_power, "power")
        volts = _quantity("--voltage", voltage, "voltage")
        found = _load(catalogue).find_motors(
            min_power=low, max_power=high, voltage=volts, motor_type=motor_type
        )
        _emit(renderer, output, lambda: catalogue_json(found), lambda c: render_motors(found, c))


@motors_app.command("show")
def show_motor(
    motor_id: IdArg,
    catalogue: CatalogueOpt = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """Every figure of one motor: envelope, efficiency model, datasheet points, source.

    Example: evcalc motors show ato-bldc-750r3
    """
    with reported_errors():
        renderer = choose_format(output_format, as_json)
        from evcalc.report.catalogue import entry_json, render_motor
        from evcalc.sizing.motor_model import dc_fit

        loaded = _load(catalogue)
        entry = loaded.motor(motor_id)
        file = loaded.files[motor_id]
        fit = dc_fit(entry)
        _emit(
            renderer,
            output,
            lambda: entry_json(entry, fit),
            lambda c: render_motor(entry, c, file, fit),
        )


@cells_app.command("list")
def list_cells(
    catalogue: CatalogueOpt = None,
    chemistry: Annotated[
        str | None, typer.Option(help="Only cells of this chemistry (NMC, NCA, LFP ...).")
    ] = None,
    cell_format: Annotated[
        str | None,
        typer.Option("--cell-format", help="Only cells of this format (18650, 21700, pouch ...)."),
    ] = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The cells, one row each (with --json: every field of every entry).

    Example: evcalc cells list --chemistry LFP
    """
    with reported_errors():
        # --format was this filter's name before every report took --format
        hint = f" (cells of a format: --cell-format {output_format})"
        renderer = choose_format(output_format, as_json, hint=hint)
        from evcalc.report.catalogue import catalogue_json, render_cells

        found = _load(catalogue).find_cells(chemistry=chemistry, cell_format=cell_format)
        _emit(renderer, output, lambda: catalogue_json(found), lambda c: render_cells(found, c))


@cells_app.command("show")
def show_cell(
    cell_id: IdArg,
    catalogue: CatalogueOpt = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """Every figure of one cell, with its source and the estimated figures.

    Example: evcalc cells show samsung-inr18650-25r
    """
    with reported_errors():
        renderer = choose_format(output_format, as_json)
        from evcalc.report.catalogue import entry_json, render_cell

        loaded = _load(catalogue)
        entry = loaded.cell(cell_id)
        file = loaded.files[cell_id]
        _emit(renderer, output, lambda: entry_json(entry), lambda c: render_cell(entry, c, file))


@supercaps_app.command("list")
def list_supercaps(
    catalogue: CatalogueOpt = None,
    kind: Annotated[
        str | None, typer.Option("--kind", help="Only cells or only modules: cell, module.")
    ] = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The supercapacitor cells and modules, one row each (with --json: every field).

    Example: evcalc supercaps list --kind module
    """
    with reported_errors():
        renderer = choose_format(output_format, as_json)
        from evcalc.errors import UsageError
        from evcalc.report.supercaps import render_supercaps, supercaps_json

        if kind is not None and kind not in ("cell", "module"):
            raise UsageError(f'--kind: given "{kind}"; expected cell or module')
        entries = _load(catalogue).supercaps.values()
        found = sorted((e for e in entries if kind in (None, e.kind)), key=lambda e: e.id)
        _emit(renderer, output, lambda: supercaps_json(found), lambda c: render_supercaps(found, c))


@supercaps_app.command("show")
def show_supercap(
    supercap_id: IdArg,
    catalogue: CatalogueOpt = None,
    output_format: FormatOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """Every figure of one supercapacitor cell or module, with its source.

    Example: evcalc supercaps show maxwell-bcap3000-k2
    """
    with reported_errors():
        renderer = choose_format(output_format, as_json)
        from evcalc.report.supercaps import render_supercap, supercaps_json

        loaded = _load(catalogue)
        entry = loaded.supercap(supercap_id)
        file = loaded.files[supercap_id]
        _emit(
            renderer,
            output,
            lambda: supercaps_json(entry),
            lambda c: render_supercap(entry, c, file),
        )
