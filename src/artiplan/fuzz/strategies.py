"""The fuzz cases, drawn by ``hypothesis`` from one seeded strategy (docs/how-to/fuzz.md).

A :class:`Case` is a corpus seed, one to three :class:`~artiplan.fuzz.mutations.Mutation`
of its files, the command that reads them (``validate`` or ``solve``) and, for ``solve``,
the planner. :func:`draw_cases` runs the strategy ``count`` times under ``hypothesis``'s
seed ``seed``, with no example database, so a seed always gives the same cases; the runner
then runs them in parallel processes (``hypothesis`` itself runs one example at a time).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from artiplan.fuzz.mutations import Kind, Mutation


class Command(enum.Enum):
    """The real command a case runs."""

    VALIDATE = "validate"
    SOLVE = "solve"


#: The planners a ``solve`` case uses: artiplan's own (an external planner that fails on
#: garbage is a status of that planner, not a defect of artiplan).
PLANNERS = ("builtin", "builtin", "builtin", "exact")
#: The kinds drawn, edits that keep a file readable more often than those that break it, so
#: that cases reach grounding, search and validation, not only the reader.
KINDS = (*Kind, *(Kind.TOKEN_REPLACE,) * 4, *(Kind.NUMBER_EDIT,) * 2, *(Kind.LINE_SWAP,) * 2,
         *(Kind.OTHER_SEED,) * 2, *(Kind.PLAN_TYPES, Kind.PLAN_ARITY, Kind.PLAN_REPEAT_STEP) * 2,
         *(Kind.MANY_OBJECTS, Kind.QUANTIFY) * 2)
#: The files a case of each seed kind has.
PDDL_FILES = ("domain", "problem", "plan")


@dataclass(frozen=True, slots=True)
class Case:
    """One fuzz case (its number is its place in the drawn list)."""

    seed: int
    mutations: tuple[Mutation, ...]
    command: Command
    planner: str
    other: int = 0


def _strategies() -> Any:
    try:
        from hypothesis import strategies as st
    except ImportError:
        from artiplan.errors import InputError

        raise InputError("the fuzz suite needs hypothesis: pip install 'artiplan[dev]'"
                         ) from None
    return st


def case_strategy(seeds: int) -> Any:
    """The strategy of one case over a corpus of ``seeds`` entries."""
    st = _strategies()
    mutation = st.builds(
        Mutation,
        kind=st.sampled_from(KINDS),
        target=st.sampled_from(["domain", "problem", "problem", "plan", "instance"]),
        a=st.integers(0, 1 << 20),
        b=st.integers(0, 1 << 20),
        data=st.binary(max_size=24),
    )
    return st.builds(
        Case,
        seed=st.integers(0, seeds - 1),
        mutations=st.lists(mutation, min_size=1, max_size=3).map(tuple),
        command=st.sampled_from(list(Command)),
        planner=st.sampled_from(PLANNERS),
        other=st.integers(0, seeds - 1),
    )


def draw_cases(seeds: int, count: int, seed: int) -> list[Case]:
    """``count`` cases, the same for the same ``seed`` (no database, generation only)."""
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as fix_seed

    cases: list[Case] = []

    @fix_seed(seed)
    @settings(max_examples=count, phases=[Phase.generate], database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(case_strategy(seeds))
    def collect(case: Case) -> None:
        cases.append(case)

    collect()
    return cases[:count]
