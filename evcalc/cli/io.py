"""Output and errors of the command line: stdout, or a file written atomically; evcalc's
errors as one line and an exit code. Light imports only (start-up time)."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from evcalc.errors import EvcalcError, UsageError
from evcalc.text import printable

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from evcalc.report.formats import Renderer, Report
    from evcalc.report.sheet import Printer


@contextmanager
def reported_errors() -> Iterator[None]:
    """Turn evcalc's errors into ``evcalc: error: ...`` on stderr and their exit code."""
    import typer

    try:
        yield
    except EvcalcError as exc:
        echo_error(exc)
        raise typer.Exit(exc.exit_code) from None


def echo_error(exc: EvcalcError) -> None:
    """``evcalc: error: ...`` on stderr."""
    import typer

    # what the user gave is quoted in the message: an escape sequence stays text
    text = "\n".join(printable(line) for line in str(exc).split("\n"))
    typer.echo(f"evcalc: error: {text}", err=True)


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder.

    A symbolic link is followed (its target is replaced); the file keeps the mode it had, or
    gets the usual one (0666 less the umask) when new.
    """
    import tempfile  # here: the module costs start-up time that --help need not pay

    if path.is_symlink():
        path = path.resolve()
    try:
        mode = path.stat().st_mode & 0o777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def emit(text: str, output: Path | None) -> None:
    """Text to stdout, or atomically to ``output``; an unwritable file is a usage error."""
    if output is None:
        sys.stdout.write(text)
        return
    try:
        write_atomically(output, text)
    except OSError as exc:
        raise UsageError(f"{output}: cannot write: {exc.strerror}") from None


def emit_report(render: Callable[[Printer], None], output: Path | None, width: int = 100) -> None:
    """Render a report into a page, then show it (rich: colour on a terminal only) or write
    it as plain text to ``output``."""
    from evcalc.report.sheet import Page, page_width, plain, show

    page = Page(page_width() if output is None else width)
    render(page)
    if output is None:
        show(page.text)
    else:
        emit(plain(page.text), output)


def print_report(renderer: Renderer, report: Report, output: Path | None) -> None:
    """A report in the format of ``renderer``, to stdout or atomically to ``output``."""
    out = renderer.render(report)
    if out.page is not None:
        emit_report(out.page, output, out.width)
    else:
        assert out.text is not None, "a renderer makes text or a page"
        emit(out.text, output)


def plot_format(path: Path, option: str = "--plot") -> str:
    """The format matplotlib is to write ``path`` in: its suffix, PNG without one.

    Checked before any work, so that a plot that cannot be drawn does not cost a sizing or a
    sweep first: matplotlib installed, the format one it writes, the name not a folder's, and
    its folder there and writable; else a usage error naming ``option``.
    """
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise UsageError(
            f"{option} needs matplotlib: pip install 'evcalc[plot]' (or pip install matplotlib)"
        ) from None
    given = f'{option}: given "{path}"'
    kinds = dict(FigureCanvasBase.get_supported_filetypes())
    tex = _missing_tex_system()  # PGF is written through a LaTeX installation
    if tex is not None:
        kinds.pop("pgf", None)
    kind = path.suffix.lstrip(".").lower() or "png"
    if kind == "pgf" and tex is not None:
        raise UsageError(
            f"{given}: PGF is written through LaTeX, and {tex} is not installed; expected "
            "another format (.pdf, .svg, .png)"
        )
    if kind not in kinds:
        raise UsageError(
            f"{given}; expected a file ending in .{', .'.join(sorted(kinds))} "
            "(or no suffix, for PNG)"
        )
    if path.is_dir():
        raise UsageError(f"{given}, a folder; expected a file name")
    folder = path.parent
    if not folder.exists():
        raise UsageError(
            f'{given}: cannot write it, no folder "{folder}"; expected a file in an existing folder'
        )
    if not folder.is_dir():
        raise UsageError(
            f'{given}: cannot write it, "{folder}" is a file; expected a file in an existing folder'
        )
    if not os.access(folder, os.W_OK | os.X_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise UsageError(
            f"{given}: cannot write it, permission denied; expected a file evcalc may write"
        )
    return kind


def save_plot(figure: Figure, path: Path, kind: str, option: str = "--plot") -> None:
    """Write a matplotlib figure to ``path`` (exactly that name) in format ``kind``, then
    close it; a file that still cannot be written (a full disk) is a usage error naming
    ``option``."""
    import matplotlib.pyplot as plt

    try:
        figure.savefig(path, format=kind)
    except OSError as exc:
        raise UsageError(
            f'{option}: given "{path}": cannot write it: {exc.strerror or exc}'
        ) from None
    except (RuntimeError, ValueError) as exc:  # a backend that cannot draw it here
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise UsageError(f'{option}: given "{path}": cannot draw it: {first}') from None
    finally:
        plt.close(figure)


def _missing_tex_system() -> str | None:
    """The LaTeX program matplotlib writes PGF with, when it is not installed; else None."""
    import shutil

    from matplotlib import rcParams

    program = str(rcParams["pgf.texsystem"])
    return None if shutil.which(program) else program
