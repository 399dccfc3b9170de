"""One root exception and a few typed children that carry where and why.

Library code raises these; only :mod:`artiplan.cli` turns them into one-line messages and
exit codes.
"""

from __future__ import annotations


class ArtiplanError(Exception):
    """Root of every error artiplan raises on purpose."""

    exit_code = 2

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line

    def __str__(self) -> str:
        where = ""
        if self.file is not None:
            where = f"{self.file}:{self.line}: " if self.line is not None else f"{self.file}: "
        return f"{where}{self.message}"


class InputError(ArtiplanError):
    """Bad input from the user: a file, an argument or a configuration (exit code 2)."""


class PDDLSyntaxError(InputError):
    """PDDL text that does not parse."""


class PDDLSemanticError(InputError):
    """PDDL that parses but is inconsistent: unknown predicate, object or type, wrong arity."""


class UnsupportedError(InputError):
    """A PDDL requirement or construct outside the fragment artiplan handles."""

    def __init__(
        self,
        message: str,
        *,
        requirement: str | None = None,
        file: str | None = None,
        line: int | None = None,
    ) -> None:
        super().__init__(message, file=file, line=line)
        self.requirement = requirement


class NotArticulatedError(InputError):
    """A task that the exact solver cannot read as an articulated-object chain."""

    def __init__(self, why: str, *, file: str | None = None, line: int | None = None) -> None:
        super().__init__(f"not an articulated-object problem: {why}", file=file, line=line)
        self.why = why


class TooLargeError(InputError):
    """A size request refused before anything is made: it would exhaust the machine."""


class SizeLimitError(TooLargeError):
    """A task inside a solver's class but beyond its documented size limit (exit code 2)."""


class PlanFileError(InputError):
    """A plan file that does not parse."""


class UnsolvableError(ArtiplanError):
    """The task provably has no plan (relaxed-unreachable goal or exhausted search)."""

    exit_code = 3


class InternalError(ArtiplanError):
    """A bug: for instance a planner produced a plan the validator rejects."""

    exit_code = 70
