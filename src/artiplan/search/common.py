"""What every search engine shares: limits, the result, progress reports, plan extraction."""

from __future__ import annotations

import enum
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from artiplan import usage
from artiplan.grounding.task import Operator, Task


class SearchStatus(enum.Enum):
    """How a search ended."""

    SOLVED = "solved"
    #: The reachable state space is exhausted: no plan exists.
    UNSOLVABLE = "unsolvable"
    #: A bounded search exhausted the states below its bound: no plan shorter than the
    #: bound exists, which says nothing about the task having a plan.
    NO_PLAN_BELOW_BOUND = "no plan below the bound"
    TIMEOUT = "timeout"
    MEMOUT = "memout"


class Clock(enum.Enum):
    """What a time limit counts: this process's CPU seconds, or the wall clock."""

    CPU = "cpu"
    WALL = "wall"

    def now(self) -> float:
        """The clock's reading (:func:`time.process_time` or :func:`time.perf_counter`)."""
        return time.process_time() if self is Clock.CPU else time.perf_counter()


@dataclass(frozen=True, slots=True)
class SearchLimits:
    """Time (``seconds`` on ``clock`` from its reading ``started``) and memory (MB of
    resident memory) budgets; ``wall_seconds`` optionally caps the wall clock as well, from
    ``wall_started``. ``started`` defaults to the clock's reading now."""

    seconds: float | None = None
    memory_mb: float | None = None
    started: float | None = None
    clock: Clock = Clock.WALL
    wall_seconds: float | None = None
    wall_started: float = field(default_factory=time.perf_counter)

    def __post_init__(self) -> None:
        if self.started is None:
            object.__setattr__(self, "started", self.clock.now())

    @property
    def start(self) -> float:
        """``started`` (always set after construction)."""
        return self.started if self.started is not None else 0.0

    def elapsed(self) -> float:
        """Seconds on ``clock`` since ``started``."""
        return self.clock.now() - self.start

    def remaining(self) -> float | None:
        """Seconds left on the tighter of the limits, or None without a time limit."""
        left = [] if self.seconds is None else [self.seconds - self.elapsed()]
        if self.wall_seconds is not None:
            left.append(self.wall_seconds - (time.perf_counter() - self.wall_started))
        return min(left) if left else None

    def window(self, seconds: float) -> SearchLimits:
        """Limits for a phase of at most ``seconds`` more on the same clock, within these."""
        left = self.remaining()
        budget = seconds if left is None else min(seconds, left)
        return SearchLimits(budget, self.memory_mb, clock=self.clock)


@dataclass(frozen=True, slots=True)
class SearchResult:
    """A plan (operators, in order) or why there is none, with counters."""

    status: SearchStatus
    plan: tuple[Operator, ...] | None = None
    expansions: int = 0
    evaluations: int = 0
    generated: int = 0
    optimal: bool = False
    stats: Mapping[str, float | int | str] = field(default_factory=dict)


#: Progress callback: (engine name, counters such as expansions, h, g, seconds).
Progress = Callable[[str, Mapping[str, float | int]], None]


def no_progress(_engine: str, _counters: Mapping[str, float | int]) -> None:
    """A progress callback that reports nothing."""


def peak_memory_mb() -> float:
    """Peak resident set size of this process, in MB (measured by :mod:`artiplan.usage`)."""
    return usage.peak_memory_mb()


def current_memory_mb() -> float:
    """Current resident set size, in MB (measured by :mod:`artiplan.usage`)."""
    return usage.current_memory_mb()


class Budget:
    """Checks the clock on every call, memory every ``period`` calls, and reports progress."""

    def __init__(
        self, limits: SearchLimits, progress: Progress, engine: str, period: int = 64
    ) -> None:
        self.limits = limits
        self.progress = progress
        self.engine = engine
        self.period = period
        self._calls = 0
        self._next_report = time.perf_counter() + 2.0
        self._now = limits.clock.now
        self._deadline = (
            limits.start + limits.seconds if limits.seconds is not None else float("inf")
        )
        # Reading CPU time is a system call (a quarter of a millisecond on a loaded VM,
        # where the wall clock costs nanoseconds); a single thread's CPU time grows no faster
        # than the wall clock, so it need not be read again before the wall clock has moved
        # on by what was left.
        self._cpu = limits.clock is Clock.CPU
        self._next_read = 0.0
        self._wall_deadline = (
            limits.wall_started + limits.wall_seconds
            if limits.wall_seconds is not None else float("inf"))

    def elapsed(self) -> float:
        """Seconds since the limits' start, on their clock."""
        return self._now() - self.limits.start

    def exceeded(self, counters: Mapping[str, float | int] | None = None) -> SearchStatus | None:
        """TIMEOUT or MEMOUT when a limit is exceeded (memory and the wall clock read every
        ``period`` calls)."""
        if self._cpu:
            wall = time.perf_counter()
            if wall >= self._next_read:
                left = self._deadline - self._now()
                if left < 0:
                    return SearchStatus.TIMEOUT
                self._next_read = wall + left
        elif time.perf_counter() > self._deadline:
            return SearchStatus.TIMEOUT
        self._calls += 1
        if self._calls % self.period:
            return None
        return self.check(counters)

    def check(self, counters: Mapping[str, float | int] | None = None) -> SearchStatus | None:
        """Check the limits now."""
        limits = self.limits
        if self._now() > self._deadline:
            return SearchStatus.TIMEOUT
        wall = time.perf_counter()
        if wall > self._wall_deadline:
            return SearchStatus.TIMEOUT
        if limits.memory_mb is not None and current_memory_mb() > limits.memory_mb:
            return SearchStatus.MEMOUT
        if counters is not None and wall >= self._next_report:
            self._next_report = wall + 2.0
            self.progress(self.engine, {**counters, "seconds": round(self.elapsed(), 2)})
        return None


def extract_plan(
    parents: Mapping[int, tuple[int, Operator | None]], goal_state: int
) -> tuple[Operator, ...]:
    """Follow parent pointers from ``goal_state`` back to the initial state."""
    steps: list[Operator] = []
    state = goal_state
    while True:
        parent, op = parents[state]
        if op is None:
            break
        steps.append(op)
        state = parent
    steps.reverse()
    return tuple(steps)


def plan_is_valid(task: Task, plan: tuple[Operator, ...]) -> bool:
    """Replay ``plan`` on the ground task (a cheap internal check, not the validator)."""
    state = task.init
    for op in plan:
        if not op.applicable(state):
            return False
        state = op.apply(state)
    return task.goal_reached(state)
