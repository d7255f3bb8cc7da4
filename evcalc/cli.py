"""The command line: thin typer commands that forward to the library.

Start-up time is a feature: only typer is imported here at module level; each command
imports what it needs when it runs.
"""

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

if TYPE_CHECKING:
    from evcalc.pipeline import Design

app = typer.Typer(
    name="evcalc",
    help="Design electric vehicles: from requirements in a TOML spec to a powertrain that "
    "meets them, and the proof.",
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
    add_completion=True,
    no_args_is_help=True,
)

from evcalc.cli_catalogue import CatalogueOpt, cells_app, motors_app  # noqa: E402

app.add_typer(motors_app, name="motors", help="The motor catalogue.")
app.add_typer(cells_app, name="cells", help="The cell catalogue.")

from evcalc.cli_sweep import sweep_command  # noqa: E402

app.command("sweep")(sweep_command)

SpecArg = Annotated[
    Path, typer.Argument(help="The vehicle spec (TOML).", metavar="SPEC", show_default=False)
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable JSON on stdout.")]
OutputOpt = Annotated[
    Path | None,
    typer.Option("--output", "-o", help="Write the report to FILE (atomically) instead."),
]


def _report(design: "Design", parts: tuple[str, ...], as_json: bool, output: Path | None) -> None:
    from evcalc.cli_io import emit, emit_report

    if as_json:
        from evcalc.report.data import design_dict, to_json

        emit(to_json(design_dict(design, parts)), output)
    else:
        from evcalc.report.terminal import render_design

        emit_report(lambda console: render_design(design, console, parts), output)
    failed = "rules" in parts and design.rules is not None and not design.rules.passed
    if not design.feasible or failed:
        raise typer.Exit(1)


def _design(
    spec_path: Path,
    steps: tuple[str, ...],
    catalogue: list[Path] | None = None,
    motor: str | None = None,
    voltage: str | None = None,
) -> "Design":
    """Load a spec, apply the command's overrides and run the pipeline's ``steps``."""
    from evcalc.errors import InputError
    from evcalc.pipeline import run
    from evcalc.spec import load_spec, with_overrides

    spec = with_overrides(load_spec(spec_path), motor=motor, voltage=voltage)
    try:
        return run(spec, str(spec_path), steps, catalogue or [])
    except InputError as exc:
        if motor is not None and exc.key == "powertrain.motor":
            # the id came from --motor, not from the spec
            raise InputError(exc.detail, key="--motor", hint=exc.hint) from None
        raise


@app.command()
def size(
    spec: SpecArg,
    catalogue: CatalogueOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The whole design: demand and every sizing step, with margins and what limits it.

    Example: evcalc size specs/city-car.toml   (--json for data; exit 1 when infeasible)
    """
    from evcalc.cli_io import reported_errors
    from evcalc.pipeline import SIZE_STEPS

    with reported_errors():
        design = _design(spec, SIZE_STEPS, catalogue)
        parts = ("mass", "stability", "demand", "motor", "pack", "cycle", "rules")
        _report(design, parts, as_json, output)


@app.command()
def demand(spec: SpecArg, as_json: JsonOpt = False, output: OutputOpt = None) -> None:
    """Mass, road-load forces and the operating points (top speed, grade, acceleration,
    hill start).

    Example: evcalc demand specs/cargo-robot.toml --json
    """
    from evcalc.cli_io import reported_errors

    with reported_errors():
        _report(_design(spec, ("demand",)), ("mass", "demand"), as_json, output)


@app.command()
def pack(
    spec: SpecArg,
    motor: Annotated[
        str | None, typer.Option("--motor", help="Size for this catalogue motor.")
    ] = None,
    voltage: Annotated[
        str | None, typer.Option("--voltage", help='Nominal pack voltage target, e.g. "48 V".')
    ] = None,
    catalogue: CatalogueOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """Pack sizing alone (M x N cells), for the chosen motor or a given one or voltage.

    Example: evcalc pack specs/delivery-trike.toml --voltage "48 V"
    """
    from evcalc.cli_io import reported_errors
    from evcalc.pipeline import SIZE_STEPS

    with reported_errors():
        design = _design(spec, SIZE_STEPS, catalogue, motor=motor, voltage=voltage)
        _report(design, ("pack",), as_json, output)


@app.command()
def cycle(
    spec: SpecArg,
    cycle_name: Annotated[
        str | None,
        typer.Option(
            "--cycle",
            help="A library cycle (evcalc cycles lists them) or a CSV file; default: the "
            "spec's requirements.cycle.",
            show_default=False,
        ),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot", help="Draw the run to FILE.png (needs the plot extra).", show_default=False
        ),
    ] = None,
    trace: Annotated[
        Path | None,
        typer.Option(
            "--trace", help="Write the step-by-step trace to FILE.csv.", show_default=False
        ),
    ] = None,
    catalogue: CatalogueOpt = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The drive-cycle check of the sized design, with its traces: energy per km, range and
    every limit at every step.

    Example: evcalc cycle specs/city-car.toml --cycle us06 --plot us06.png --trace us06.csv
    """
    from evcalc.cli_io import reported_errors

    with reported_errors():
        _cycle(spec, cycle_name, plot, trace, catalogue, as_json, output)


def _cycle(
    spec_path: Path,
    cycle_name: str | None,
    plot: Path | None,
    trace: Path | None,
    catalogue: list[Path] | None,
    as_json: bool,
    output: Path | None,
) -> None:
    from evcalc.cli_io import emit, plot_format, save_plot
    from evcalc.pipeline import SIZE_STEPS, run
    from evcalc.spec import load_spec

    kind = None if plot is None else plot_format(plot)  # before the sizing it would waste
    spec = load_spec(spec_path)
    design = run(spec, str(spec_path), SIZE_STEPS, catalogue or [], cycle=cycle_name)
    check = design.cycle
    if check is not None:
        from evcalc.report.cycle import plot_cycle, trace_csv

        motor = design.motor.motor if design.motor is not None else None
        if trace is not None:
            emit(trace_csv(check, motor), trace)
        if plot is not None and kind is not None and motor is not None:
            save_plot(plot_cycle(check, motor), plot, kind)
    elif plot is not None or trace is not None:
        # nothing to draw or trace: say so, rather than leave the files silently unwritten
        given = " and ".join(
            f"{option} {path}" for option, path in (("--plot", plot), ("--trace", trace)) if path
        )
        typer.echo(
            f"evcalc: {given}: not written: the design is infeasible before the cycle check "
            "(the reasons follow)",
            err=True,
        )
    _report(design, ("cycle",), as_json, output)


@app.command()
def check(
    specs: Annotated[
        list[Path],
        typer.Argument(
            help="Vehicle specs (TOML) to check.", metavar="SPEC...", show_default=False
        ),
    ],
    output_format: Annotated[
        str,
        typer.Option(
            "--format",
            help="text | json | junit | github (workflow annotations) | markdown.",
            metavar="FORMAT",
            show_default=False,
        ),
    ] = "text",
    catalogue: CatalogueOpt = None,
    output: OutputOpt = None,
) -> None:
    """The design rules, as a CI step: exit 0 when every rule of every spec passes, 1 when
    one fails or a design is infeasible, 2 on bad input (the other specs are still checked).

    Example: evcalc check specs/*.toml --format github
    """
    from evcalc.cli_io import reported_errors

    with reported_errors():
        code = _check(specs, output_format, catalogue or [], output)
    raise typer.Exit(code)


def _check(
    specs: list[Path], output_format: str, catalogue: list[Path], output: Path | None
) -> int:
    from evcalc.checks import check_specs, exit_code
    from evcalc.cli_io import echo_error, emit, emit_report
    from evcalc.errors import UsageError
    from evcalc.report import rules as report

    if output_format not in report.FORMATS:
        raise UsageError(
            f'--format: given "{output_format}"; expected one of {", ".join(report.FORMATS)}'
        )
    outcomes = check_specs(specs, catalogue)
    for o in outcomes:  # on stderr as in every command; the report lists them too
        if o.error is not None:
            echo_error(o.error)
    if output_format == "text":
        emit_report(lambda console: report.render_check(outcomes, console), output, width=120)
    else:
        render = {
            "json": report.check_json,
            "junit": report.check_junit,
            "github": report.check_github,
            "markdown": report.check_markdown,
        }[output_format]
        emit(render(outcomes), output)
    return exit_code(outcomes)


def _opt(help_text: str) -> Any:
    return typer.Option(help=help_text, show_default=False)


@app.command()
def rollover(
    spec: Annotated[
        Path | None, typer.Argument(help="A vehicle spec; or give the options below instead.")
    ] = None,
    layout: Annotated[str | None, _opt("two-wheeler | three-wheeler-delta | ... ")] = None,
    wheelbase: Annotated[str | None, _opt('e.g. "1.9 m"')] = None,
    cg_to_front_axle: Annotated[str | None, _opt("horizontal CG to front axle")] = None,
    cg_height: Annotated[str | None, _opt("CG height")] = None,
    track: Annotated[str | None, _opt("track (three-wheelers: the two-wheel axle)")] = None,
    friction: Annotated[str | None, _opt("peak tyre-road friction [default 0.8]")] = None,
    driven_axle: Annotated[str | None, _opt("front | rear | all [default rear]")] = None,
    braked_axle: Annotated[str | None, _opt("front | rear | all [default all]")] = None,
    mass: Annotated[str | None, _opt("total mass, for axle loads")] = None,
    max_steering_angle: Annotated[str | None, _opt('e.g. "35 deg", for the turn radius')] = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """Stability and traction limits: how fast it may accelerate, brake, climb and corner.

    Example: evcalc rollover --layout three-wheeler-delta --wheelbase "1.9 m"
    --cg-to-front-axle "1.2 m" --cg-height "0.75 m" --track "1.1 m"
    """
    options = {
        "layout": layout,
        "wheelbase": wheelbase,
        "cg_to_front_axle": cg_to_front_axle,
        "cg_height": cg_height,
        "track": track,
        "friction": friction,
        "driven_axle": driven_axle,
        "braked_axle": braked_axle,
        "mass": mass,
        "max_steering_angle": max_steering_angle,
    }
    from evcalc.cli_io import reported_errors

    with reported_errors():
        _rollover(spec, options, as_json, output)


def _rollover(
    spec: Path | None, options: dict[str, str | None], as_json: bool, output: Path | None
) -> None:
    from evcalc.cli_io import emit, emit_report
    from evcalc.errors import UsageError

    if spec is not None:
        given = [f"--{k.replace('_', '-')}" for k, v in options.items() if v is not None]
        if given:
            raise UsageError(f"give a spec or geometry options, not both ({', '.join(given)})")
        _report(_design(spec, ("stability",)), ("stability",), as_json, output)
        return
    from evcalc.sizing.stability import Geometry, stability_limits
    from evcalc.spec import parse_stability_options

    if options["layout"] is None:
        raise UsageError(
            "give a spec, or at least --layout, --wheelbase, --cg-to-front-axle and --cg-height"
        )
    numeric = {k: _number_or_text(v) for k, v in options.items()}
    stab = stability_limits(Geometry.from_options(parse_stability_options(numeric)))
    if as_json:
        from evcalc.report.data import stability_only_dict, to_json

        emit(to_json(stability_only_dict(stab)), output)
        return
    from evcalc.report.terminal import render_stability

    emit_report(lambda console: render_stability(stab, {}, console), output)


def _number_or_text(value: str | None) -> object:
    """An option as TOML would give it: a bare number becomes a number."""
    if value is None:
        return None
    try:
        return float(value)
    except ValueError:
        return value


@app.command()
def cycles(
    names: Annotated[
        list[str] | None,
        typer.Argument(
            help="Cycles to show: library names or CSV files (default: the whole library).",
            metavar="[NAME|FILE.csv]...",
            show_default=False,
        ),
    ] = None,
    as_json: JsonOpt = False,
    output: OutputOpt = None,
) -> None:
    """The cycle library: name, duration, distance, max and mean speed of each cycle.

    Example: evcalc cycles wltc3b my-route.csv --json
    """
    from evcalc.cli_io import emit, emit_report, reported_errors

    with reported_errors():
        from evcalc.cycles import cycle_names, resolve_cycle
        from evcalc.report.cycles import cycles_json, render_cycles

        # a CSV file named here is read from the working directory
        found = [
            resolve_cycle(name, spec_file="", key="", folder=".") for name in names or cycle_names()
        ]
        if as_json:
            emit(cycles_json(found), output)
        else:
            emit_report(lambda console: render_cycles(found, console), output, width=120)


@app.command()
def schema(
    output: OutputOpt = None,
    sweep: Annotated[
        bool, typer.Option("--sweep", help="The schema of the sweep file instead.")
    ] = False,
) -> None:
    """The JSON Schema of the spec format (for editors: taplo / Even Better TOML).

    Example: evcalc schema -o evcalc-spec.schema.json
    """
    from evcalc.cli_io import emit, reported_errors
    from evcalc.report.data import to_json
    from evcalc.spec import spec_json_schema

    with reported_errors():
        if sweep:
            from evcalc.sweeps.model import sweep_json_schema

            emit(to_json(sweep_json_schema()), output)
            return
        emit(to_json(spec_json_schema()), output)


@app.command()
def init(
    path: Annotated[Path, typer.Argument(help="Where to write the spec.")] = Path("vehicle.toml"),
    layout: Annotated[
        str,
        typer.Option(
            "--layout",
            help="four-wheeler (a compact car) | two-wheeler (a moped) | three-wheeler-delta "
            "(a cargo trike) | three-wheeler-tadpole (a microcar).",
        ),
    ] = "four-wheeler",
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented starter spec that sizes as it is (never overwrites without --force).

    Example: evcalc init trike.toml --layout three-wheeler-delta && evcalc size trike.toml
    """
    from evcalc.cli_io import emit, reported_errors
    from evcalc.errors import UsageError
    from evcalc.starter import LAYOUTS, starter_spec

    with reported_errors():
        if layout not in LAYOUTS:
            raise UsageError(f"--layout: given {layout!r}; expected one of {', '.join(LAYOUTS)}")
        if path.exists() and not force:
            raise UsageError(f"{path}: already exists; pass --force to overwrite it")
        emit(starter_spec(layout), path)
    typer.echo(f"wrote {path}; next: evcalc size {path}")


def _version(value: bool) -> None:
    if value:
        from evcalc import __version__

        typer.echo(f"evcalc {__version__}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Design electric vehicles: from requirements in a TOML spec to a powertrain that meets
    them, and the proof."""


def main() -> None:
    """Run the command line (the ``evcalc`` console script and ``python -m evcalc``)."""
    # evcalc uses no pydantic plugins; pydantic's documented switch spares it the scan of
    # every installed package's metadata for them on each start
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    # evcalc's arrays are small (a chunk of designs by a cycle's steps): BLAS threads would
    # only cost start-up, where OpenBLAS starts one per core and they spin beside the main
    # thread. A user's own setting is kept.
    for threads in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(threads, "1")
    app()
