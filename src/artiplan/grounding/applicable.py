"""Applicable operators of a state by array tests, for tasks with many operators.

:class:`~artiplan.grounding.task.SuccessorGenerator` indexes each operator by one
precondition fact and tests every operator indexed by a true fact with two big-integer
operations; on tpp p30 (43 440 operators) that is 5 ms a state, more than the heuristic.
Here the preconditions are a CSR matrix over the facts: one gather of the state's fact
values and one ``logical_and.reduceat`` test them all (negative preconditions likewise),
and the operators come out in the generator's order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Generic, Protocol, TypeVar

import numpy as np
import numpy.typing as npt


class Masked(Protocol):
    """An operator as far as applicability goes: its precondition and negated facts."""

    @property
    def pre(self) -> int: ...

    @property
    def neg(self) -> int: ...


Op = TypeVar("Op", bound=Masked)


def _facts(mask: int) -> list[int]:
    """Indices of the set bits of ``mask``."""
    found = []
    while mask:
        low = mask & -mask
        found.append(low.bit_length() - 1)
        mask ^= low
    return found


def csr(rows: Sequence[Sequence[int]]) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Row pointers (one more than the rows: row ``i`` is ``flat[ptr[i]:ptr[i + 1]]``) and
    the concatenated rows."""
    ptr = np.zeros(len(rows) + 1, dtype=np.int64)
    ptr[1:] = np.cumsum([len(r) for r in rows])
    flat = np.fromiter((x for r in rows for x in r), dtype=np.int64, count=int(ptr[-1]))
    return ptr, flat


def fact_values(state: int, nfacts: int) -> npt.NDArray[np.bool_]:
    """The state's ``nfacts`` facts as booleans (numpy unpacks a big integer far faster than
    popping its bits)."""
    raw = np.frombuffer(state.to_bytes((nfacts + 7) // 8, "little"), dtype=np.uint8)
    return np.unpackbits(raw, bitorder="little")[:nfacts].astype(bool)


class ApplicableArrays(Generic[Op]):
    """The operators ``ops`` (the first ``always`` without preconditions) as arrays."""

    def __init__(self, ops: Sequence[Op], nfacts: int, always: int) -> None:
        self.ops = list(ops)
        self.nfacts = nfacts
        self.always = always
        # reduceat takes each row's start; no row is empty (the first ``always`` have no
        # preconditions and are left out, only operators with negated facts are listed).
        pre_ptr, self.pre_facts = csr([_facts(op.pre) for op in self.ops[always:]])
        self.pre_starts = pre_ptr[:-1]
        negated = [i for i, op in enumerate(self.ops) if op.neg]
        self.negated = np.array(negated, dtype=np.int64)
        neg_ptr, self.neg_facts = csr([_facts(self.ops[i].neg) for i in negated])
        self.neg_starts = neg_ptr[:-1]

    def applicable(self, state: int) -> list[Op]:
        """The operators applicable in ``state``, in the order given."""
        true = fact_values(state, self.nfacts)
        ok = np.ones(len(self.ops), dtype=bool)
        if len(self.pre_facts):
            ok[self.always:] = np.logical_and.reduceat(true[self.pre_facts], self.pre_starts)
        if len(self.negated):
            ok[self.negated] &= ~np.logical_or.reduceat(true[self.neg_facts], self.neg_starts)
        ops = self.ops
        return [ops[i] for i in np.flatnonzero(ok).tolist()]
