"""The one place where numbers from the command line are checked, with their allowed ranges.

Each reader takes the text and returns the value, or raises ``ValueError`` whose message
states the allowed range and what was given (``must be …, got 'nan'``). The CLI turns them
into ``argparse`` types (:mod:`artiplan.cli.values`), bench suites use them as their
options' ``parse`` hooks (:mod:`artiplan.bench.options`); docs/explanation/limits.md.
"""

from __future__ import annotations

import math

#: The longest time limit accepted: about 11 days (the paper's cutoff is 300 s). Larger
#: values would overflow the kernel's limits; ``inf`` and ``nan`` are never limits.
MAX_SECONDS = 1_000_000.0
#: The largest memory limit accepted, in MB (10 TB).
MAX_MEGABYTES = 10_000_000


def _number(text: str, span: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"must be {span}, got {text!r}") from None


def whole(text: str, lo: int | None = None, hi: int | None = None) -> int:
    """``text`` as a whole number in ``lo..hi`` (a missing bound is no bound)."""
    span = {(True, True): f" in {lo}..{hi}", (True, False): f", at least {lo}",
            (False, True): f", at most {hi}", (False, False): ""}[(lo is not None, hi is not None)]
    try:
        value = int(text.strip())
    except ValueError:
        raise ValueError(f"must be a whole number{span}, got {text!r}") from None
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ValueError(f"must be a whole number{span}, got {text!r}")
    return value


def seconds(text: str) -> float:
    """A time limit in seconds: finite, > 0 and at most :data:`MAX_SECONDS`."""
    span = f"a number of seconds in (0, {MAX_SECONDS:.0f}]"
    value = _number(text, span)
    if not (math.isfinite(value) and 0 < value <= MAX_SECONDS):
        raise ValueError(f"must be {span}, got {text!r}")
    return value


def megabytes(text: str) -> int:
    """A memory limit in MB: a whole number in 1..:data:`MAX_MEGABYTES`."""
    return whole(text, 1, MAX_MEGABYTES)


def count(text: str) -> int:
    """A count of things (seeds, jobs, repeats): a whole number ≥ 1."""
    return whole(text, 1)


#: The most parallel runs accepted: each is a whole process (a planner, a fuzz case).
MAX_JOBS = 256


def jobs(text: str) -> int:
    """A number of parallel processes: 1..:data:`MAX_JOBS`."""
    return whole(text, 1, MAX_JOBS)


def angle_step(text: str) -> int:
    """An angle step δ in degrees: 1..180 and dividing 360, so the grid has ≥ 2 angles."""
    span = "whole degrees in 1..180 that divide 360"
    try:
        value = whole(text, 1, 180)
    except ValueError:
        raise ValueError(f"must be {span}, got {text!r}") from None
    if 360 % value:
        raise ValueError(f"must be {span} ({value} does not divide 360)")
    return value


def joint_sizes(text: str) -> list[tuple[int, int]]:
    """Comma-separated ``NxSTEP`` pairs (``1000x10``): a :func:`count` and an :func:`angle_step`."""
    sizes = []
    for item in text.split(","):
        number, sep, step = item.strip().partition("x")
        if not sep:
            raise ValueError(f"must be comma-separated NxSTEP pairs such as 1000x10, got {item!r}")
        try:
            sizes.append((count(number), angle_step(step)))
        except ValueError as exc:
            raise ValueError(f"{item.strip()!r}: {exc}") from None
    return sizes


def probability(text: str, *, below_one: bool = False) -> float:
    """A probability in [0, 1] (or [0, 1) with ``below_one``)."""
    span = "a probability in " + ("[0, 1)" if below_one else "[0, 1]")
    value = _number(text, span)
    high_ok = value < 1 if below_one else value <= 1
    if not (value >= 0 and high_ok):
        raise ValueError(f"must be {span}, got {text!r}")
    return value


def finite(text: str) -> float:
    """A finite number (a coordinate in metres, say)."""
    span = "a finite number"
    value = _number(text, span)
    if not math.isfinite(value):
        raise ValueError(f"must be {span}, got {text!r}")
    return value


def nonnegative(text: str) -> float:
    """A finite number ≥ 0 (a noise σ in degrees, say)."""
    span = "a finite number ≥ 0"
    value = _number(text, span)
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"must be {span}, got {text!r}")
    return value
