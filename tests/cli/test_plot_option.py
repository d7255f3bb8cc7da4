"""--plot FILE of evcalc cycle and evcalc sweep: a file matplotlib cannot write is a usage error
naming the option, what was given and what was expected (exit 2, no traceback), found before
any design is sized or swept; a name without a suffix is a PNG of exactly that name."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from tests.conftest import ROOT

pytest.importorskip("matplotlib")

runner = CliRunner()
CITY = str(ROOT / "specs" / "city-car.toml")
PNG = b"\x89PNG\r\n\x1a\n"


def run(*args: str) -> tuple[int, str, str]:
    result = runner.invoke(app, list(args), env={"COLUMNS": "100", "NO_COLOR": "1"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout, result.stderr


def command(name: str, plot: Path, folder: Path) -> list[str]:
    if name == "cycle":
        return ["cycle", CITY, "--plot", str(plot)]
    return [
        "sweep",
        CITY,
        "--vary",
        "battery.parallel=28:32:2",
        "--pareto",
        "mass,energy",
        "--plot",
        str(plot),
        "--workers",
        "1",
        "-o",
        str(folder / "rows.csv"),
    ]


@pytest.fixture
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Sizing and planning a sweep fail the test: the plot's path is checked before them."""

    def expensive(*args: object, **kwargs: object) -> None:
        raise AssertionError("sized or swept before the --plot path was checked")

    monkeypatch.setattr("evcalc.pipeline.run", expensive)
    monkeypatch.setattr("evcalc.sweeps.plan.build_plan", expensive)


@pytest.mark.parametrize("name", ["cycle", "sweep"])
@pytest.mark.parametrize(
    ("plot", "says"),
    [
        # matplotlib raised ValueError: Format 'txt' is not supported
        ("run.txt", "expected a file ending in .avif, .eps, "),
        # FileNotFoundError from savefig
        (
            "no/such/run.png",
            'cannot write it, no folder "{tmp}/no/such"; expected a file in an existing folder',
        ),
        # IsADirectoryError from savefig
        ("", "a folder; expected a file name"),
        # NotADirectoryError from savefig: the folder named is a file
        (
            "rows.txt/run.png",
            'cannot write it, "{tmp}/rows.txt" is a file; expected a file in an existing folder',
        ),
    ],
)
def test_a_plot_evcalc_cannot_write_is_refused_before_any_work(
    tmp_path: Path, no_work: None, name: str, plot: str, says: str
) -> None:
    (tmp_path / "rows.txt").write_text("a file\n")
    path = tmp_path / plot
    code, out, err = run(*command(name, path, tmp_path))
    assert code == 2, out + err
    assert err.startswith(f'evcalc: error: --plot: given "{path}"'), err
    assert says.format(tmp=tmp_path) in err
    assert len(err.splitlines()) <= 2
    assert not (tmp_path / "rows.csv").exists()  # no sweep began


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write in a read-only folder")
@pytest.mark.parametrize("name", ["cycle", "sweep"])
def test_a_plot_in_a_folder_evcalc_may_not_write_is_refused(
    tmp_path: Path, no_work: None, name: str
) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        code, _, err = run(*command(name, locked / "run.png", tmp_path))
    finally:
        locked.chmod(0o700)
    assert code == 2
    assert err.startswith(f'evcalc: error: --plot: given "{locked / "run.png"}"')
    assert "cannot write it, permission denied; expected a file evcalc may write" in err


def test_plot_without_matplotlib_is_refused_before_the_sweep(tmp_path: Path) -> None:
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "import evcalc.sweeps.plan as plan\n"
        "plan.build_plan = None  # planning would fail: the check must come first\n"
        "from evcalc.cli import main\n"
        f"sys.argv = ['evcalc', *{command('sweep', tmp_path / 'x.png', tmp_path)!r}]\n"
        "main()\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith("evcalc: error: --plot needs matplotlib: ")
    assert "evcalc[plot]" in done.stderr


@pytest.mark.parametrize("name", ["cycle", "sweep"])
def test_a_plot_without_a_suffix_is_a_png_of_that_name(tmp_path: Path, name: str) -> None:
    plot = tmp_path / "run"
    code, out, err = run(*command(name, plot, tmp_path))
    assert code == 0, out + err
    assert plot.read_bytes()[:8] == PNG
    assert not (tmp_path / "run.png").exists()


def test_a_sweep_plot_in_another_format_is_written_in_it(tmp_path: Path) -> None:
    plot = tmp_path / "front.svg"
    code, out, err = run(*command("sweep", plot, tmp_path))
    assert code == 0, out + err
    assert "<svg" in plot.read_text()[:1000]
    assert f"front drawn to {plot}" in out


@pytest.mark.parametrize("name", ["cycle", "sweep"])
def test_a_pgf_plot_without_latex_is_refused_before_any_work(
    tmp_path: Path, no_work: None, name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # matplotlib lists PGF but writes it through LaTeX: without it savefig raised RuntimeError
    monkeypatch.setattr("shutil.which", lambda program: None)
    path = tmp_path / "run.pgf"
    code, out, err = run(*command(name, path, tmp_path))
    assert code == 2, out + err
    assert err.startswith(f'evcalc: error: --plot: given "{path}": PGF is written through LaTeX')
    assert "is not installed; expected another format" in err


def test_a_figure_a_backend_cannot_draw_is_a_usage_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import matplotlib.figure

    from evcalc.cli.io import save_plot
    from evcalc.errors import UsageError

    def refuses(self: object, *args: object, **kwargs: object) -> None:
        raise RuntimeError("'xelatex' not found; install it\nmore detail")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", refuses)
    with pytest.raises(UsageError) as caught:
        save_plot(matplotlib.figure.Figure(), tmp_path / "run.pgf", "pgf")
    assert str(caught.value) == (
        f"--plot: given \"{tmp_path / 'run.pgf'}\": cannot draw it: 'xelatex' not found; install it"
    )
