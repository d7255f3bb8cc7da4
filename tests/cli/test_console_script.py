"""The ``evcalc`` console script (``evcalc.cli:run``) ends the process without the
interpreter's teardown when that teardown would only free memory: what it prints and the exit
status stay those of a normal exit, and the teardown still runs when it has work to do."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

CITY = str(ROOT / "specs" / "city-car.toml")
SCRIPT = str(Path(sys.executable).with_name("evcalc"))  # the console script: evcalc.cli:run
LEADS = ([SCRIPT], [sys.executable, "-m", "evcalc"])  # it, and a normal exit to compare with
# streams buffered, as a user's are (PYTHONUNBUFFERED would hide a missing flush)
ENV = {
    **{k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"},
    "COLUMNS": "100",
    "NO_COLOR": "1",
}


def _bad_spec(tmp_path: Path) -> str:
    path = tmp_path / "bad.toml"
    path.write_text('[vehicle]\nlayout = "hovercraft"\n')
    return str(path)


def _infeasible_spec(tmp_path: Path) -> str:
    path = tmp_path / "fast.toml"
    text = (ROOT / "specs" / "city-car.toml").read_text()
    path.write_text(text.replace('top_speed = "120 km/h"', 'top_speed = "1000 km/h"'))
    return str(path)


@pytest.mark.parametrize(
    ("args", "status"),
    [
        pytest.param(lambda tmp: ["size", CITY], 0, id="size"),
        # about 60 kB, more than a pipe holds; 4 kB, still in the stream's buffer at the end
        pytest.param(lambda tmp: ["size", CITY, "--json"], 0, id="size-json"),
        pytest.param(lambda tmp: ["demand", CITY, "--json"], 0, id="demand-json"),
        pytest.param(lambda tmp: ["size", _infeasible_spec(tmp)], 1, id="infeasible"),
        pytest.param(lambda tmp: ["size", _bad_spec(tmp)], 2, id="bad-spec"),
        pytest.param(lambda tmp: ["--version"], 0, id="version"),
        pytest.param(lambda tmp: ["no-such-command"], 2, id="unknown-command"),
    ],
)
def test_the_console_script_prints_and_exits_as_a_normal_exit_does(
    tmp_path: Path, args: object, status: int
) -> None:
    argv = args(tmp_path)  # type: ignore[operator]
    fast = subprocess.run([SCRIPT, *argv], capture_output=True, text=True, env=ENV)
    normal = subprocess.run(
        [sys.executable, "-m", "evcalc", *argv], capture_output=True, text=True, env=ENV
    )
    assert fast.returncode == normal.returncode == status
    assert fast.stdout == normal.stdout
    assert fast.stderr == normal.stderr.replace("python -m evcalc", "evcalc")
    if status == 0:
        assert len(fast.stdout) > 10


# a module-level object whose finaliser writes to stderr: it runs only when the interpreter
# tears the process down
_MARKED = (
    "import os, sys\n"
    "class Marker:\n"
    "    def __del__(self):\n"
    "        os.write(2, b'torn down')\n"
    "marker = Marker()\n"
    "{before}\n"
    "sys.argv = ['evcalc', '--version']\n"
    "from evcalc.cli import run\n"
    "run()\n"
)


def _marked(before: str) -> subprocess.CompletedProcess[str]:
    code = _MARKED.format(before=before)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV)


def test_without_exit_work_the_teardown_is_skipped() -> None:
    done = _marked("")
    assert done.returncode == 0
    assert done.stdout.startswith("evcalc ")
    assert "torn down" not in done.stderr


def test_an_exit_function_gets_the_whole_teardown(tmp_path: Path) -> None:
    flag = tmp_path / "ran"
    done = _marked(f"import atexit; atexit.register(lambda: open({str(flag)!r}, 'w').close())")
    assert done.returncode == 0
    assert flag.exists()
    assert "torn down" in done.stderr


def test_a_running_thread_gets_the_whole_teardown() -> None:
    done = _marked(
        "import threading, time\n"
        "threading.Thread(target=lambda: (time.sleep(0.3), os.write(1, b'thread done'))).start()"
    )
    assert done.returncode == 0
    assert "thread done" in done.stdout
    assert "torn down" in done.stderr


def _in_run(argv: list[str], probe: str, env: dict[str, str] | None = None) -> str:
    """What ``probe`` prints when evaluated in place of the command ``run()`` would run."""
    code = (
        "import gc, os, sys\n"
        "import evcalc.cli as cli\n"
        f"cli._only = lambda name: (lambda: print({probe}))\n"
        f"sys.argv = ['evcalc', *{argv!r}]\n"
        "cli.run()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env or ENV
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_the_cyclic_collector_is_off_for_a_short_command_and_on_for_a_sweep() -> None:
    assert _in_run(["size", CITY], "gc.isenabled()") == "False"
    assert _in_run(["sweep", CITY, "--vary", "battery.parallel=20:30:5"], "gc.isenabled()") == (
        "True"
    )


def test_blas_runs_one_thread_unless_the_user_says_otherwise() -> None:
    probe = "os.environ['OPENBLAS_NUM_THREADS'], os.environ['MKL_NUM_THREADS']"
    plain = {k: v for k, v in ENV.items() if not k.endswith("_NUM_THREADS")}
    assert _in_run(["size", CITY], probe, plain) == "1 1"
    assert _in_run(["size", CITY], probe, {**plain, "OPENBLAS_NUM_THREADS": "4"}) == "4 1"


def _both(argv: list[str], **how: object) -> tuple[subprocess.CompletedProcess[str], ...]:
    """``argv`` run by the console script and by ``python -m evcalc`` (a normal exit)."""
    return tuple(
        subprocess.run([*lead, *argv], text=True, env=ENV, **how)  # type: ignore[call-overload]
        for lead in LEADS
    )


@pytest.mark.parametrize("closed", [1, 2], ids=["stdout", "stderr"])
@pytest.mark.parametrize(
    ("argv", "status"),
    [(["--version"], 0), (["size", "{bad}"], 2), (["init", "--force", "{new}"], 0)],
    ids=["version", "bad-spec", "init"],
)
def test_a_stream_closed_by_the_caller_changes_no_exit_status(
    tmp_path: Path, closed: int, argv: list[str], status: int
) -> None:
    args = [a.format(bad=_bad_spec(tmp_path), new=tmp_path / "new.toml") for a in argv]
    fast, normal = _both(args, preexec_fn=lambda: os.close(closed), capture_output=False)
    assert fast.returncode == normal.returncode == status


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_output_that_cannot_be_written_ends_with_status_120_and_says_why() -> None:
    # `evcalc cycles` prints about 5 kB: more than the stream's buffer holds, less than it
    # writes through at once, so that the failing write is the flush at the end
    with open("/dev/full", "w") as full:
        fast, normal = _both(["cycles"], stdout=full, stderr=subprocess.PIPE)
    assert fast.returncode == normal.returncode == 120
    assert "No space left on device" in fast.stderr


def test_a_reader_gone_before_the_output_ends_with_status_120_and_no_message() -> None:
    statuses = []
    for lead in LEADS:
        read, write = os.pipe()
        os.close(read)  # the reader is gone before evcalc writes
        done = subprocess.run([*lead, "cycles"], stdout=write, stderr=subprocess.PIPE, env=ENV)
        os.close(write)
        statuses.append(done.returncode)
        if lead[0] == SCRIPT:
            assert done.stderr == b""  # a normal exit prints "Exception ignored ... BrokenPipe"
    assert statuses == [120, 120]


@pytest.mark.parametrize(
    "argv",
    [
        ["size", CITY, "-o", "{out}/report.txt"],
        ["cycle", CITY, "--trace", "{out}/trace.csv", "--json", "-o", "{out}/cycle.json"],
        ["check", CITY, "--format", "junit", "-o", "{out}/check.xml"],
        [
            "sweep",
            CITY,
            "--vary",
            "battery.parallel=20:40:5",
            "--workers",
            "1",
            "-o",
            "{out}/s.csv",
        ],
        ["init", "--layout", "two-wheeler", "{out}/bike.toml"],
    ],
    ids=["size", "cycle", "check", "sweep", "init"],
)
def test_files_written_are_those_of_a_normal_exit(tmp_path: Path, argv: list[str]) -> None:
    """A file left to the teardown to flush or close would be cut short by the fast exit."""
    written = []
    for lead in LEADS:
        out = tmp_path / str(len(written))
        out.mkdir()
        args = [a.format(out=out) for a in argv]
        done = subprocess.run([*lead, *args], capture_output=True, text=True, env=ENV)
        assert done.returncode == 0, done.stderr
        written.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert written[0] == written[1]
    assert written[0] and all(len(data) > 100 for data in written[0].values())
