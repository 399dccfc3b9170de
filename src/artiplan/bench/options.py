"""What a bench suite is for the CLI: its options as a frozen dataclass, and its run function.

A suite declares each option as a dataclass field made with :func:`option` (help text, an
optional short flag, a parser for the text, choices); ``artiplan.cli.bench`` builds the
``argparse`` sub-command from those fields, so that a new suite needs no CLI code
(docs/how-to/extend.md). Parsers raise ``ValueError`` with a message for bad text.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TextIO, TypeVar

from artiplan import values

T = TypeVar("T")
OptionsT = TypeVar("OptionsT")


@dataclass(frozen=True, slots=True)
class Option:
    """How one options field appears on the command line, as ``--field-name``."""

    help: str | None = None
    short: str | None = None
    parse: Callable[[str], Any] | None = None
    choices: tuple[str, ...] | None = None
    metavar: str | None = None
    aliases: tuple[str, ...] = ()
    repeat: bool = False
    positional: bool = False


def option(default: T, help: str | None = None, *, short: str | None = None,
           parse: Callable[[str], Any] | None = None, choices: tuple[str, ...] | None = None,
           metavar: str | None = None, aliases: tuple[str, ...] = (), repeat: bool = False,
           positional: bool = False) -> T:
    """A field of a suite's options dataclass, with what the CLI needs to offer it.

    A ``bool`` field is a flag; ``int``, ``float``, ``str`` and ``Path`` fields (or ``None``
    able) are read as such; any other type needs ``parse``. ``aliases`` are older spellings
    of the flag that still work. A ``repeat`` field is a tuple of the values of every use of
    the flag. A ``positional`` field is a required argument without a flag (``artiplan bench
    ipc DIR``); its default serves only callers that build the options in code.
    """
    declared = Option(help, short, parse, choices, metavar, aliases, repeat, positional)
    return field(default=default, metadata={"option": declared})


def option_of(metadata: Any) -> Option:
    """The :class:`Option` of a dataclass field's metadata (a plain one if undeclared)."""
    declared = metadata.get("option")
    return declared if isinstance(declared, Option) else Option()


@dataclass(frozen=True, slots=True)
class Suite(Generic[OptionsT]):
    """A benchmark: its one-line help, its options type, and how to run it.

    ``run(options, log)`` returns the report for stdout ('' when it only writes files) and
    writes progress and notes to ``log`` (the CLI passes stderr).
    """

    help: str
    options: type[OptionsT]
    run: Callable[[OptionsT, TextIO], str]


def int_list(text: str) -> tuple[int, ...]:
    """``3,4,5`` → (3, 4, 5)."""
    try:
        values = tuple(int(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise ValueError(f"expected comma-separated integers, got {text!r}") from None
    if not values:
        raise ValueError("expected at least one integer")
    return values


def joints_list(text: str) -> tuple[int, ...]:
    """``3,4,5`` → (3, 4, 5), each a number of joints ≥ 1."""
    return tuple(values.count(str(value)) for value in int_list(text))


def step_list(text: str) -> tuple[int, ...]:
    """``90,60`` → (90, 60), each an angle step (:func:`artiplan.values.angle_step`)."""
    return tuple(values.angle_step(str(value)) for value in int_list(text))


def name_list(text: str) -> tuple[str, ...]:
    """``a, b`` → ('a', 'b')."""
    return tuple(part.strip() for part in text.split(",") if part.strip())


@dataclass(frozen=True, slots=True)
class CommandPlannerOptions:
    """Named command planners, usable in ``--planners`` like registry names
    (docs/how-to/reproduce-paper.md): ``--planner-cmd probe='probe -d {domain} …'``."""

    planner_cmd: tuple[str, ...] = option(
        (), "NAME='TEMPLATE': a command planner called NAME (repeatable)", repeat=True,
        metavar="NAME=TEMPLATE")
    plan_glob: tuple[str, ...] = option(
        (), "NAME=GLOB: where NAME writes its plan(s) (repeatable; default {plan}*)",
        repeat=True, metavar="NAME=GLOB")


@dataclass(frozen=True, slots=True)
class SweepOptions(CommandPlannerOptions):
    """Options shared by every sweep: output, planners, cutoff, parallelism, resume."""

    output: Path = option(Path("bench"), "output directory", short="-o")
    planners: tuple[str, ...] | None = option(None, "comma-separated registry names",
                                              parse=name_list)
    timeout: float | None = option(None, "cutoff in CPU seconds", parse=values.seconds)
    jobs: int | None = option(None, "parallel runs on this machine (default: number of cores)",
                              parse=values.jobs)
    dask: str | None = option(None, "run on a Dask cluster, e.g. tcp://host:8786",
                              metavar="ADDRESS")
    resume: bool = option(False, "keep finished runs in DIR/results.csv and run only the rest")
    retry_errors: bool = option(False, "with --resume, also re-run the runs that ended in error")
    force: bool = option(False, "start over in a DIR that holds an earlier sweep's results "
                         "(its runs are discarded)")
