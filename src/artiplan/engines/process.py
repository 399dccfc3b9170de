"""Run one planner command under CPU, wall and memory limits, in its own process group.

The command runs in a new session (so its process group is its own), with ``RLIMIT_CPU``
and ``RLIMIT_AS`` set before ``exec``. A monitor loop sums the CPU time of every live
process of the group and kills the WHOLE group (SIGTERM, then SIGKILL) when the run is over
its CPU budget or its wall time; when the main process exits on its own, any process it
left behind in the group is killed too, so no planner leaves orphans.

CPU seconds come from ``os.wait4`` on the main process: the kernel's rusage
of that one child and of every descendant it waited for (Fast Downward's driver waits for
its translate and search children). That is exact per run even when several runs go in
parallel threads, unlike deltas of ``getrusage(RUSAGE_CHILDREN)``. Peak memory is the
largest ``VmHWM`` seen by the monitor, or wait4's ``ru_maxrss`` when that is above our own peak
(a spawned child inherits the parent's peak RSS into ``ru_maxrss``, so a smaller figure is
not the planner's).
"""

from __future__ import annotations

import contextlib
import math
import os
import resource
import select
import signal
import subprocess
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import psutil

from artiplan.engines.protocol import Limits, Status

#: Seconds between SIGTERM to the group and SIGKILL to what is left of it.
TERMINATE_GRACE = 0.5
#: CPU seconds the group may run past its budget before the monitor kills it; the per-process
#: RLIMIT_CPU fires first for a single busy process, so the planner can report its own timeout.
CPU_GRACE = 1.0
#: Longest pause between two samples of the group (CPU total, peak memory, descendants).
SAMPLE_INTERVAL = 0.05
#: Wall limit used when a run has a CPU limit but no wall limit: a sleeping planner uses no CPU
#: and would otherwise never stop.
DEFAULT_WALL_FACTOR = 2.0

_MEMORY_WORDS = (
    "memoryerror",
    "std::bad_alloc",
    "cannot allocate memory",
    "out of memory",
    "memory exhausted",
    "not enough memory",
)


@dataclass(frozen=True, slots=True)
class RunOutcome:
    """How a limited command ended, with its resource usage."""

    argv: tuple[str, ...]
    returncode: int  # exit status, or -signal if a signal ended the main process
    cpu_seconds: float
    wall_seconds: float
    peak_memory_mb: float
    log_path: Path
    wall_timeout: bool = False
    cpu_timeout: bool = False

    @property
    def signal(self) -> int | None:
        """The signal that ended the main process, if one did."""
        return -self.returncode if self.returncode < 0 else None

    def log_text(self) -> str:
        """The command's log (command line, stdout and stderr), '' if unreadable."""
        try:
            return self.log_path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return ""


def effective_wall_limit(limits: Limits) -> float | None:
    """The wall limit a run really gets: the given one, else a multiple of the CPU limit."""
    if limits.wall_seconds is not None:
        return limits.wall_seconds
    if limits.cpu_seconds is not None:
        return DEFAULT_WALL_FACTOR * limits.cpu_seconds + 10.0
    return None


def _limit_setter(limits: Limits) -> Callable[[], None]:
    """A ``preexec_fn`` that installs the per-process rlimits (inherited by every child)."""
    cpu = limits.cpu_seconds
    memory = limits.memory_mb

    def set_limits() -> None:
        # Runs in the forked child before exec: only async-signal-safe-ish C calls here.
        if cpu is not None:
            soft = max(1, math.ceil(cpu))
            resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 2))
        if memory is not None:
            size = memory * 1024 * 1024
            resource.setrlimit(resource.RLIMIT_AS, (size, size))

    return set_limits


def _peak_rss_mb(pid: int | str) -> float:
    """``VmHWM`` of a process in MB: its own peak RSS since its last ``exec``."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0.0


def _sample(root: psutil.Process | None) -> tuple[float, float, list[psutil.Process]]:
    """CPU seconds, largest peak RSS (MB) and the live descendants of the group's main process.

    Each live process counts its own time plus that of the children it has reaped; a
    process not yet reaped still counts in its own row, so the sum is the group's total.
    """
    cpu = 0.0
    rss = 0.0
    if root is None:
        return cpu, rss, []
    try:
        descendants = root.children(recursive=True)
    except psutil.Error:
        return cpu, rss, []
    # A descendant that left the group (setsid) is still the planner's: it counts too.
    for proc in [root, *descendants]:
        try:
            times = proc.cpu_times()
            cpu += times.user + times.system + times.children_user + times.children_system
            rss = max(rss, _peak_rss_mb(proc.pid))
        except (psutil.Error, OSError):
            continue
    return cpu, rss, descendants


def _kill_group(pgid: int, stragglers: Sequence[psutil.Process]) -> None:
    """SIGTERM the group, wait briefly, then SIGKILL it and any straggler seen before."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, signal.SIGTERM)
    deadline = time.monotonic() + TERMINATE_GRACE
    while time.monotonic() < deadline:
        if not _group_alive(pgid):
            break
        time.sleep(0.02)
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, signal.SIGKILL)
    # A descendant that left the group (setsid) is still ours to stop.
    for proc in stragglers:
        with contextlib.suppress(psutil.Error):
            proc.kill()


def _group_alive(pgid: int) -> bool:
    """Whether a process of the group is still running (a zombie main process is not)."""
    for proc in psutil.process_iter():
        with contextlib.suppress(psutil.Error, OSError):
            if os.getpgid(proc.pid) == pgid and proc.status() != psutil.STATUS_ZOMBIE:
                return True
    return False


class _Monitor:
    """Polls one running group: its CPU total, peak memory, descendants, and the limits."""

    def __init__(self, pid: int, start: float, wall_limit: float | None, cpu_limit: float | None):
        self.pid = self.pgid = pid
        self.start = start
        self.wall_limit = wall_limit
        self.cpu_limit = cpu_limit
        self.cpu = 0.0
        self.peak_mb = 0.0
        self.wall_timeout = False
        self.cpu_timeout = False
        self.seen: dict[int, psutil.Process] = {}
        try:
            self.root: psutil.Process | None = psutil.Process(pid)
        except psutil.Error:
            self.root = None
        # A pidfd turns readable when the process exits: no polling latency at the end.
        try:
            self.pidfd: int | None = os.pidfd_open(pid)
        except (AttributeError, OSError):
            self.pidfd = None

    def watch(self) -> None:
        """Return when the main process has exited, or after killing the group on a limit."""
        pause = 0.001
        while True:
            # Wait without reaping, so the group id stays ours until the group is dead.
            info = os.waitid(os.P_PID, self.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
            if info is not None and info.si_pid == self.pid:
                return
            elapsed = time.monotonic() - self.start
            cpu, rss, descendants = _sample(self.root)
            self.cpu = max(self.cpu, cpu)
            self.peak_mb = max(self.peak_mb, rss)
            for child in descendants:
                self.seen.setdefault(child.pid, child)
            if self.wall_limit is not None and elapsed > self.wall_limit:
                self.wall_timeout = True
            elif self.cpu_limit is not None and cpu > self.cpu_limit + CPU_GRACE:
                self.cpu_timeout = True
            if self.wall_timeout or self.cpu_timeout:
                _kill_group(self.pgid, list(self.seen.values()))
                return
            self._wait_for_exit(pause)
            pause = min(SAMPLE_INTERVAL, pause * 2)

    def _wait_for_exit(self, seconds: float) -> None:
        """Sleep up to ``seconds``, waking at once when the main process exits (pidfd)."""
        if self.pidfd is None:
            time.sleep(seconds)
            return
        select.select([self.pidfd], [], [], seconds)

    def close(self) -> None:
        """Release the pidfd."""
        if self.pidfd is not None:
            os.close(self.pidfd)
            self.pidfd = None

    def kill_all(self) -> None:
        """SIGKILL whatever is left of the group, and every descendant ever seen."""
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self.pgid, signal.SIGKILL)
        for straggler in self.seen.values():
            # psutil checks the creation time, so a reused pid is never hit.
            with contextlib.suppress(psutil.Error):
                straggler.kill()


def run_limited(
    argv: Sequence[str],
    *,
    cwd: Path,
    log_path: Path,
    limits: Limits,
    env: Mapping[str, str] | None = None,
) -> RunOutcome:
    """Run ``argv`` (no shell) in ``cwd`` under ``limits``; stdout and stderr go to ``log_path``.

    The exact command line is the log's first line. Never raises for a failing command; an
    ``OSError`` is raised only if the command cannot be started at all.
    """
    command = tuple(str(part) for part in argv)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with log_path.open("w", encoding="utf-8") as log:
        log.write("$ " + subprocess.list2cmdline(command) + "\n")
        log.flush()
        # The spawned child inherits our own peak RSS into its ru_maxrss (fork and vfork
        # alike), so a wait4 figure not above it says nothing about the planner.
        parent_peak_mb = _peak_rss_mb("self")
        start = time.monotonic()
        proc = subprocess.Popen(  # argv comes from our adapters: no shell
            command,
            cwd=cwd,
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=subprocess.STDOUT,
            env=dict(env) if env is not None else None,
            start_new_session=True,
            preexec_fn=_limit_setter(limits),  # noqa: PLW1509 - only setrlimit runs there
        )
    monitor = _Monitor(proc.pid, start, effective_wall_limit(limits), limits.cpu_seconds)
    try:
        monitor.watch()
    finally:
        monitor.close()
        # Whatever happened (a normal exit, a timeout, KeyboardInterrupt), nothing the run
        # started survives it: leftovers of a finished main process are killed outright.
        monitor.kill_all()
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)  # Popen must not reap it again
    wall = time.monotonic() - start
    rusage_cpu = usage.ru_utime + usage.ru_stime
    # Killed grandchildren are never reaped by the main process: keep the monitor's figure.
    cpu_seconds = max(rusage_cpu, monitor.cpu)
    rusage_peak = usage.ru_maxrss / 1024  # KB on Linux
    peak_mb = max(rusage_peak if rusage_peak > parent_peak_mb else 0.0, monitor.peak_mb)
    return RunOutcome(
        argv=command,
        returncode=proc.returncode,
        cpu_seconds=cpu_seconds,
        wall_seconds=wall,
        peak_memory_mb=peak_mb,
        log_path=log_path,
        wall_timeout=monitor.wall_timeout,
        cpu_timeout=monitor.cpu_timeout,
    )


def limit_status(outcome: RunOutcome, limits: Limits) -> Status | None:
    """TIMEOUT or MEMOUT if the run ended by hitting a limit, else None.

    CPU limit (SIGXCPU, or SIGKILL past the hard limit) or wall timeout → TIMEOUT; a memory
    failure reported in the log (MemoryError, bad_alloc, …) → MEMOUT.
    """
    if outcome.wall_timeout or outcome.cpu_timeout:
        return Status.TIMEOUT
    sig = outcome.signal
    if sig == signal.SIGXCPU:
        return Status.TIMEOUT
    if (
        sig == signal.SIGKILL
        and limits.cpu_seconds is not None
        and outcome.cpu_seconds >= limits.cpu_seconds
    ):
        return Status.TIMEOUT
    if outcome.returncode != 0 and mentions_memory(outcome.log_text()):
        return Status.MEMOUT
    return None


def mentions_memory(text: str) -> bool:
    """Whether a log reports running out of memory."""
    lowered = text[-20000:].lower()
    return any(word in lowered for word in _MEMORY_WORDS)


def last_line(text: str, default: str = "") -> str:
    """The last non-empty line of ``text`` (for one-line error messages), at most 200 chars."""
    for line in reversed(text.splitlines()):
        stripped = line.strip()
        if stripped:
            return stripped[:200]
    return default
