"""RHW landmarks (Richter, Helmert and Westphal, AAAI 2008) over the ground task.

Back-chaining from the goal facts: for a landmark L not true initially, the relaxed task in
which L is never made true (its facts never added, the operators that add one of them
unconditionally left out) says which operators could achieve L first — those whose
precondition, and for a conditional achiever its effect condition, is still reachable.
Their shared preconditions (an operator's own precondition, plus the condition every one of
its effects achieving L needs) are landmarks ordered greedy-necessarily before L; their
preconditions of one predicate that every first achiever has are a disjunctive landmark
(two to four facts, none true initially, none a fact landmark); in the domain transition
graph of L's SAS+ variable, a value every path from the initial value to L passes is a
landmark ordered naturally before L; and L is ordered naturally before every fact landmark
that is unreachable without it (and not added by an operator that also adds L).

Facts are the ground task's (positive) facts, derived ones included (axioms are achievers
too); negative preconditions and goals add no landmarks. The SAS+ variables are the task's
exactly-one groups (:func:`artiplan.grounding.invariants.sas_variables`). A ``deadline``
(a :func:`time.process_time` or wall-clock reading, with the matching ``clock``) stops the
back-chaining early: what has been found is still a set of landmarks, only fewer.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from artiplan.grounding.invariants import Variable
from artiplan.grounding.task import Task, bits
from artiplan.search.heuristics.relaxed import RelaxedGraph
from artiplan.search.landmarks.graph import Landmark, LandmarkGraph, Ordering, OrderingKind

#: Disjunctive landmarks have at most this many facts (larger ones say little).
MAX_DISJUNCTION = 4
#: An achiever is an operator index, or ``-1 - k`` for the task's axiom ``k``.
Achiever = int


@dataclass(slots=True)
class _Node:
    """A landmark while the graph is built (mutable: a disjunction may become a fact)."""

    facts: tuple[int, ...]
    goal: bool = False
    #: Child node id -> ordering kind (the strongest found).
    children: dict[int, OrderingKind] = field(default_factory=dict)
    parents: dict[int, OrderingKind] = field(default_factory=dict)
    #: Facts unreachable while this landmark is never true (for the natural orderings).
    unreachable: int = 0
    first_achievers: tuple[Achiever, ...] | None = None
    cost: int = 0

    @property
    def mask(self) -> int:
        mask = 0
        for f in self.facts:
            mask |= 1 << f
        return mask


class _Achievers:
    """Who adds each fact: operators (unconditionally or through a conditional effect) and
    axioms, with the conditions they need."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.unconditional: dict[int, list[int]] = {}
        for i, op in enumerate(task.operators):
            for f in bits(op.add):
                self.unconditional.setdefault(f, []).append(i)
        # Effect groups are shared: index each once, with the operators owning it.
        self.group_owners: dict[int, list[int]] = {}
        self.conditional: dict[int, list[tuple[int, int]]] = {}  # fact -> (group, condition)
        for i, op in enumerate(task.operators):
            for group in op.groups:
                key = id(group)
                owners = self.group_owners.get(key)
                if owners is None:
                    self.group_owners[key] = owners = []
                    for eff in group.effects():
                        for f in bits(eff.add):
                            self.conditional.setdefault(f, []).append((key, eff.pre))
                owners.append(i)
        self.axioms: dict[int, list[int]] = {}  # derived fact -> axiom indices
        self.axiom_pre: list[int] = []
        if task.axioms is not None:
            for k, axiom in enumerate(task.axioms.axioms):
                self.axiom_pre.append(axiom.pre)
                for f in bits(axiom.head):
                    self.axioms.setdefault(f, []).append(k)
        self._ops_of: dict[int, int] = {}

    def operators_adding(self, fact: int) -> int:
        """The operators with an effect adding ``fact``, as a mask over operator indices."""
        mask = self._ops_of.get(fact)
        if mask is None:
            mask = 0
            for i in self.unconditional.get(fact, ()):
                mask |= 1 << i
            for key, _ in self.conditional.get(fact, ()):
                for i in self.group_owners[key]:
                    mask |= 1 << i
            self._ops_of[fact] = mask
        return mask

    def conditions(self, facts: tuple[int, ...]) -> dict[Achiever, list[int]]:
        """Every achiever of one of ``facts`` with the effect conditions under which it does
        (an empty list: unconditionally)."""
        found: dict[Achiever, list[int]] = {}
        unconditional: set[Achiever] = set()
        for f in facts:
            for i in self.unconditional.get(f, ()):
                unconditional.add(i)
            for k in self.axioms.get(f, ()):
                unconditional.add(-1 - k)
            for key, pre in self.conditional.get(f, ()):
                for i in self.group_owners[key]:
                    found.setdefault(i, []).append(pre)
        for a in unconditional:
            found[a] = []
        return found

    def precondition(self, achiever: Achiever) -> int:
        """The precondition mask of an operator or axiom."""
        if achiever >= 0:
            return self.task.operators[achiever].pre
        return self.axiom_pre[-1 - achiever]

    def cost(self, achiever: Achiever) -> int:
        """An operator's cost; an axiom costs nothing."""
        return self.task.operators[achiever].cost if achiever >= 0 else 0


class _Reachability:
    """Relaxed reachability of the facts with some facts never made true."""

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)
        self.nfacts = len(task.facts)
        self.init = task.init
        graph = self.graph
        self.start = [f for f in bits(task.init)] + [
            node for bit, node in graph.negated if not task.init & bit]

    def reachable(self, excluded: int, excluded_actions: frozenset[int]) -> int:
        """The mask of the facts reachable without ever adding an ``excluded`` fact and
        without the relaxed actions ``excluded_actions`` (operator indices)."""
        graph, nfacts = self.graph, self.nfacts
        trigger, effects = graph.trigger, graph.eff
        remaining = graph.precount[:]
        done = bytearray(graph.nnodes)
        stack: list[int] = []
        for node in self.start:
            if node >= nfacts or not excluded >> node & 1:
                done[node] = 1
                stack.append(node)
        for j in graph.free:
            if j not in excluded_actions:
                for t in effects[j]:
                    if not done[t] and (t >= nfacts or not excluded >> t & 1):
                        done[t] = 1
                        stack.append(t)
        reached: list[int] = []
        while stack:
            node = stack.pop()
            if node < nfacts:
                reached.append(node)
            for j in trigger[node]:
                left = remaining[j] - 1
                remaining[j] = left
                if not left and j not in excluded_actions:
                    for t in effects[j]:
                        if not done[t] and (t >= nfacts or not excluded >> t & 1):
                            done[t] = 1
                            stack.append(t)
        mask = 0
        for f in reached:
            mask |= 1 << f
        return mask


class _DomainTransitions:
    """The SAS+ variables and, per variable, which value an operator can lead to from which."""

    def __init__(self, task: Task, variables: list[Variable]) -> None:
        self.variables = variables
        self.var_of: dict[int, int] = {}
        for i, var in enumerate(self.variables):
            for f in var.facts:
                self.var_of[f] = i
        self.successors: dict[int, set[int]] = {}
        watched = sum(v.mask for v in self.variables)
        seen: set[int] = set()
        for op in self.tasks_units(task, seen):
            pre, add = op
            for target in bits(add & watched):
                var = self.variables[self.var_of[target]]
                sources = pre & var.mask
                for source in bits(sources) if sources else var.facts:
                    if source != target:
                        self.successors.setdefault(source, set()).add(target)

    @staticmethod
    def tasks_units(task: Task, seen: set[int]) -> list[tuple[int, int]]:
        """(condition, add) of every operator and conditional effect (a shared group once;
        its effects without the owners' preconditions, which only adds transitions)."""
        units = [(op.pre, op.add) for op in task.operators]
        for op in task.operators:
            for group in op.groups:
                if id(group) not in seen:
                    seen.add(id(group))
                    units.extend((eff.pre, eff.add) for eff in group.effects())
        return units

    def connected(self, start: int, target: int, excluded: set[int]) -> bool:
        """Whether ``target`` is reachable from ``start`` avoiding the ``excluded`` values."""
        if start in excluded:
            return False
        closed = set(excluded)
        closed.add(start)
        queue = deque([start])
        while queue:
            value = queue.popleft()
            for nxt in self.successors.get(value, ()):
                if nxt == target:
                    return True
                if nxt not in closed:
                    closed.add(nxt)
                    queue.append(nxt)
        return False


class _Builder:
    """One run of the RHW back-chaining."""

    def __init__(self, task: Task, variables: list[Variable], deadline: float | None,
                 clock: Callable[[], float]) -> None:
        self.task = task
        self.deadline = deadline
        self.clock = clock
        self.achievers = _Achievers(task)
        self.reach = _Reachability(task)
        self.dtg = _DomainTransitions(task, variables)
        self.nodes: list[_Node] = []
        self.simple: dict[int, int] = {}  # fact -> node id of the fact landmark
        self.disjunctive: dict[int, int] = {}  # fact -> node id of its disjunctive landmark
        self.open: deque[int] = deque()
        self.queued: set[int] = set()
        self.complete = True

    # -- the graph ---------------------------------------------------------------------
    def _new(self, facts: tuple[int, ...], goal: bool = False) -> int:
        node_id = len(self.nodes)
        self.nodes.append(_Node(tuple(sorted(facts)), goal))
        if len(facts) == 1:
            self.simple[facts[0]] = node_id
        else:
            for f in facts:
                self.disjunctive[f] = node_id
        self._enqueue(node_id)
        return node_id

    def _enqueue(self, node_id: int) -> None:
        if node_id not in self.queued:
            self.queued.add(node_id)
            self.open.append(node_id)

    def order(self, before: int, after: int, kind: OrderingKind) -> None:
        """Add ``before → after``; an existing weaker ordering of the pair is replaced."""
        if before == after:
            return
        old = self.nodes[before].children.get(after)
        if old is None or old < kind:
            self.nodes[before].children[after] = kind
            self.nodes[after].parents[before] = kind

    def found_fact(self, fact: int, after: int, kind: OrderingKind) -> None:
        """``fact`` is a landmark ordered before node ``after``."""
        existing = self.simple.get(fact)
        if existing is not None:
            self.order(existing, after, kind)
            return
        disjunction = self.disjunctive.get(fact)
        if disjunction is not None:
            # A fact landmark says more than a disjunction holding it: the node becomes the
            # fact; orderings from the disjunction do not hold for the fact alone.
            node = self.nodes[disjunction]
            for f in node.facts:
                self.disjunctive.pop(f, None)
            for child in node.children:
                self.nodes[child].parents.pop(disjunction, None)
            node.children.clear()
            node.facts = (fact,)
            self.simple[fact] = disjunction
            self._enqueue(disjunction)
            self.order(disjunction, after, kind)
            return
        self.order(self._new((fact,)), after, kind)

    def found_disjunction(self, facts: frozenset[int], after: int) -> None:
        """``facts`` is a disjunctive landmark greedy-necessarily before node ``after``."""
        if facts & set(bits(self.task.init)) or any(f in self.simple for f in facts):
            return
        overlap = {self.disjunctive[f] for f in facts if f in self.disjunctive}
        if overlap:
            if len(overlap) == 1:
                node_id = overlap.pop()
                if set(self.nodes[node_id].facts) == facts:
                    self.order(node_id, after, OrderingKind.GREEDY_NECESSARY)
            return  # overlapping another disjunction: not added
        self.order(self._new(tuple(facts)), after, OrderingKind.GREEDY_NECESSARY)

    def expired(self) -> bool:
        """Whether the deadline has passed."""
        return self.deadline is not None and self.clock() > self.deadline

    # -- back-chaining -----------------------------------------------------------------
    def run(self) -> None:
        """Back-chain from the goal facts until no landmark is left open."""
        for f in bits(self.task.goal):
            self._new((f,), goal=True)
        while self.open:
            if self.expired():
                self.complete = False
                return
            node_id = self.open.popleft()
            self.queued.discard(node_id)
            if self.nodes[node_id].mask & self.task.init:
                continue
            self.expand(node_id)
        self.forward_orders()

    def expand(self, node_id: int) -> None:
        """Find the landmarks ordered before a landmark not true initially."""
        node = self.nodes[node_id]
        facts, mask = node.facts, node.mask
        conditions = self.achievers.conditions(facts)
        excluded_ops = frozenset(a for a, conds in conditions.items() if a >= 0 and not conds)
        reached = self.reach.reachable(mask, excluded_ops)
        node.unreachable = ~reached & ((1 << len(self.task.facts)) - 1) & ~mask
        first: list[Achiever] = []
        greedy: list[int] = []
        for achiever, conds in conditions.items():
            pre = self.achievers.precondition(achiever)
            if pre & reached != pre:
                continue
            if conds and not any(c & reached == c for c in conds):
                continue
            first.append(achiever)
            shared_condition = 0
            if conds:
                shared_condition = conds[0]
                for c in conds[1:]:
                    shared_condition &= c
            greedy.append(pre | shared_condition)
        node.first_achievers = tuple(sorted(first))
        node.cost = min((self.achievers.cost(a) for a in first), default=0)
        if not first:
            return
        shared = greedy[0]
        for pre in greedy[1:]:
            shared &= pre
        for f in bits(shared):
            self.found_fact(f, node_id, OrderingKind.GREEDY_NECESSARY)
        if len(facts) == 1:
            self.dtg_landmarks(facts[0], node_id, reached)
        self.disjunctions(greedy, node_id)

    def dtg_landmarks(self, fact: int, node_id: int, reached: int) -> None:
        """Values every DTG path from the initial value to ``fact`` passes."""
        var_index = self.dtg.var_of.get(fact)
        if var_index is None:
            return
        var = self.dtg.variables[var_index]
        start = (self.task.init & var.mask).bit_length() - 1
        unreached = {v for v in var.facts if v != fact and not reached >> v & 1}
        for value in var.facts:
            if value == fact or value in unreached:
                continue
            if not self.dtg.connected(start, fact, unreached | {value}):
                self.found_fact(value, node_id, OrderingKind.NATURAL)

    def disjunctions(self, greedy: list[int], node_id: int) -> None:
        """Preconditions of one predicate that every first achiever has."""
        facts = self.task.facts
        by_class: dict[str, set[int]] = {}
        users: dict[str, set[int]] = {}
        for k, pre in enumerate(greedy):
            for f in bits(pre):
                predicate = facts[f][0]
                if predicate.startswith("@") or f in self.simple:
                    continue
                by_class.setdefault(predicate, set()).add(f)
                users.setdefault(predicate, set()).add(k)
        for predicate, members in by_class.items():
            if len(users[predicate]) == len(greedy) and 1 < len(members) <= MAX_DISJUNCTION:
                self.found_disjunction(frozenset(members), node_id)

    def forward_orders(self) -> None:
        """L before every fact landmark unreachable without L, unless one operator adds both."""
        adding = self.achievers.operators_adding
        simple_mask = 0
        for f in self.simple:
            simple_mask |= 1 << f
        for node_id, node in enumerate(self.nodes):
            candidates = node.unreachable & simple_mask
            if not candidates:
                continue
            if self.expired():
                self.complete = False
                return
            ops = 0
            for f in node.facts:
                ops |= adding(f)
            for f in bits(candidates):
                if not adding(f) & ops:
                    self.order(node_id, self.simple[f], OrderingKind.NATURAL)

    # -- the result --------------------------------------------------------------------
    def graph(self) -> LandmarkGraph:
        """The frozen graph."""
        landmarks = []
        goal = self.task.goal
        for node in self.nodes:
            every = self.achievers.conditions(node.facts)
            achievers = tuple(sorted(a for a in every if a >= 0))
            first = node.first_achievers
            if first is None:  # true initially: never back-chained
                cost = min((self.achievers.cost(a) for a in achievers), default=0)
                first_ops = achievers
            else:
                cost = node.cost
                first_ops = tuple(a for a in first if a >= 0)
            landmarks.append(Landmark(
                node.facts, node.mask, bool(node.mask & goal), achievers, first_ops, cost,
                derived=any(a < 0 for a in every)))
        orderings = tuple(sorted(
            Ordering(before, after, kind)
            for before, node in enumerate(self.nodes)
            for after, kind in node.children.items()))
        return LandmarkGraph(tuple(landmarks), orderings)


def rhw_graph(
    task: Task,
    variables: list[Variable],
    deadline: float | None = None,
    clock: Callable[[], float] = time.process_time,
) -> tuple[LandmarkGraph, bool]:
    """The RHW landmarks and orderings of ``task`` given its SAS+ ``variables``, and whether
    the back-chaining finished before ``deadline`` (a reading of ``clock``)."""
    builder = _Builder(task, variables, deadline, clock)
    builder.run()
    return builder.graph(), builder.complete
