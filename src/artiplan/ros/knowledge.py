"""The ``knowledge`` node: the scene knowledge base, updated by every perception.

The knowledge base is the OWL ontology of :mod:`artiplan.ontology` behind
:class:`~artiplan.robot.knowledge.KnowledgeBase` (docs/ontology.md). Every
``/artiplan/object_state`` (and every ``/artiplan/knowledge/update`` call) is a perception:
checked by the ontology's shapes, accepted (the belief follows it, a link not seen keeping
its latest bin) or refused with a report naming link and constraint, and kept in the
history either way. It serves the planning problem generated from the belief by SPARQL
(``/artiplan/knowledge/problem``), the history (``/artiplan/knowledge/history``) and
read-only SPARQL queries with typed answers (``/artiplan/knowledge/query``).
"""

from __future__ import annotations

import datetime
import decimal
import random
import threading
from dataclasses import dataclass
from typing import Any

from artiplan.errors import ArtiplanError
from artiplan.formulations import Model, Variant, formulation
from artiplan.model import Configuration, Grid
from artiplan.ontology import LinkReading, PerceptionInput, QueryResult, Source
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.scene import preset
from artiplan.robot.tasks import lying_task
from artiplan.ros import convert
from artiplan.ros.node import callback_group, make_base, rejection, settings_of, spin
from artiplan.ros.settings import topic

#: ``ObjectState.source`` → the ontology's sources.
SOURCES = {0: Source.TAGS, 1: Source.DEPTH, 2: Source.TRUTH}


@dataclass(frozen=True, slots=True)
class Record:
    """One perception received: the message, whether the knowledge base took it, why not."""

    state: Any
    accepted: bool
    report: tuple[str, ...]


def perception(msg: Any) -> PerceptionInput:
    """A checked ``ObjectState`` as the ontology's perception: each link's absolute
    orientation (``None``: not seen) and confidence."""
    links = tuple(LinkReading(link.name or f"l{i}",
                              float(link.orientation_deg) if link.seen else None,
                              float(link.confidence) if link.seen else None)
                  for i, link in enumerate(msg.links, 1))
    return PerceptionInput(SOURCES[msg.source], links)


def cell(cell_type: Any, value: object) -> Any:
    """One typed ``QueryCell`` of a query answer's value."""
    out = cell_type()
    if value is None:
        out.kind = cell_type.KIND_NONE
    elif isinstance(value, bool):  # before int: a bool is an int in Python
        out.kind, out.bool_value = cell_type.KIND_BOOL, value
    elif isinstance(value, int):
        out.kind, out.int_value = cell_type.KIND_INT, value
    elif isinstance(value, float | decimal.Decimal):
        out.kind, out.float_value = cell_type.KIND_FLOAT, float(value)
    elif isinstance(value, datetime.datetime):
        out.kind, out.string_value = cell_type.KIND_STRING, value.isoformat()
    else:
        out.kind, out.string_value = cell_type.KIND_STRING, str(value)
    return out


class SceneKnowledge:
    """The knowledge base and the messages it was given, without ROS (the node wraps it)."""

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.history: list[Record] = []
        self.lock = threading.Lock()  # the ontology's store: one writer at a time

    def update(self, msg: Any) -> Record:
        """Take one ``ObjectState``: checked, then perceived by the ontology."""
        try:
            convert.check_object_state(msg, self.kb.obj.joints)
        except convert.Rejected as exc:
            record = Record(msg, False, (f"rejected: {exc}",))
        else:
            with self.lock:
                result = self.kb.perceive(perception(msg))
                belief = self.kb.belief
            if result.accepted:
                angles = list(belief.relative_degrees())
                record = Record(msg, True, (f"belief {angles} (joint angles)",))
            else:
                record = Record(msg, False, tuple(result.report().splitlines()) or
                                ("refused",))
        with self.lock:
            self.history.append(record)
        return record

    def problem(self, model: str, variant: str) -> tuple[str, str, Configuration]:
        """The domain and problem PDDL from the belief now, in ``model``/``variant``."""
        chosen = Model.parse(model) if model else self.kb.model
        kind = Variant(variant) if variant else self.kb.variant
        with self.lock:
            problem = self.kb.problem_text(chosen, kind)
            belief = self.kb.belief
        return formulation(chosen, kind).domain_text(), problem, belief

    def query(self, sparql: str) -> QueryResult:
        """A read-only SPARQL query over the ontology."""
        with self.lock:
            return self.kb.query(sparql)


class KnowledgeNode(make_base()):  # type: ignore[misc]
    """The knowledge base as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("knowledge", namespace="/artiplan")
        self.settings = settings_of(self)
        self._reject = rejection(self, "object_state")

    def on_configure(self, state: Any) -> Any:
        from artiplan_interfaces.msg import ObjectState
        from artiplan_interfaces.srv import (
            GetHistory,
            GetProblem,
            KnowledgeQuery,
            KnowledgeUpdate,
        )
        from rclpy.lifecycle import TransitionCallbackReturn

        s = self.settings
        chosen = preset(s.preset)
        obj, grid = chosen.object(), Grid(s.step)
        # The task's goal, drawn as the world drew its task (the same seed).
        initial, goal = lying_task(obj, grid, random.Random(s.seed))
        self.scene = SceneKnowledge(KnowledgeBase(obj, grid, Model.parse(s.model), goal,
                                                  initial, source=Source.TASK,
                                                  joint_kind=chosen.kind.value))
        g = callback_group()
        self.create_subscription(ObjectState, topic("object_state"), self._on_state, 50,
                                 callback_group=g)
        self.create_service(KnowledgeUpdate, topic("knowledge/update"), self._on_update,
                            callback_group=g)
        self.create_service(KnowledgeQuery, topic("knowledge/query"), self._on_query,
                            callback_group=g)
        self.create_service(GetProblem, topic("knowledge/problem"), self._on_problem,
                            callback_group=g)
        self.create_service(GetHistory, topic("knowledge/history"), self._on_history,
                            callback_group=g)
        return TransitionCallbackReturn.SUCCESS

    def _on_state(self, msg: Any) -> None:
        if self.active:
            record = self.scene.update(msg)
            if record.report[0].startswith("rejected"):
                self._reject(record.report[0].removeprefix("rejected: "))

    def _on_update(self, request: Any, response: Any) -> Any:
        if not self.active:
            response.accepted, response.report = False, ["the knowledge base is not active"]
            return response
        record = self.scene.update(request.state)
        response.accepted, response.report = record.accepted, list(record.report)
        return response

    def _on_query(self, request: Any, response: Any) -> Any:
        from artiplan_interfaces.msg import QueryCell, QueryRow

        try:
            answer = self.scene.query(request.sparql)
        except (ArtiplanError, ValueError, SyntaxError) as exc:
            response.success, response.message = False, str(exc)
            return response
        response.success, response.columns = True, list(answer.columns)
        response.rows = [QueryRow(cells=[cell(QueryCell, v) for v in row])
                         for row in answer.rows]
        return response

    def _on_problem(self, request: Any, response: Any) -> Any:
        try:
            domain, problem, belief = self.scene.problem(request.model, request.variant)
        except (ArtiplanError, ValueError) as exc:
            response.success, response.message = False, str(exc)
            return response
        response.success, response.domain_pddl, response.problem_pddl = True, domain, problem
        response.belief_deg = [float(d) for d in belief.relative_degrees()]
        return response

    def _on_history(self, request: Any, response: Any) -> Any:
        from artiplan_interfaces.msg import KnowledgeRecord

        with self.scene.lock:
            records = list(self.scene.history)
        response.total = len(records)
        if request.last:
            records = records[-int(request.last):]
        response.records = [KnowledgeRecord(state=r.state, accepted=r.accepted,
                                            report="; ".join(r.report)) for r in records]
        return response


def main(args: list[str] | None = None) -> int:
    """Run the knowledge node in this process."""
    return spin(KnowledgeNode, args, single=True)
