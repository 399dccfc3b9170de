"""The ``knowledge`` node: the scene knowledge base, updated by every perception.

It takes every ``/artiplan/object_state`` (and ``/artiplan/knowledge/update`` calls): a
state whose every link was seen becomes the belief (each orientation discretised on the
grid in the model's frame); any other is kept in the history as not accepted, with the
reason. It serves the planning problem generated from the belief
(``/artiplan/knowledge/problem``, the formulation's PDDL, as
:class:`~artiplan.robot.knowledge.KnowledgeBase` writes it), the history
(``/artiplan/knowledge/history``) and queries (``/artiplan/knowledge/query``).
"""

from __future__ import annotations

import random
import threading
from dataclasses import dataclass
from typing import Any

from artiplan.errors import ArtiplanError
from artiplan.formulations import Model, Variant, formulation
from artiplan.model import Configuration, Grid
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.scene import preset
from artiplan.robot.tasks import lying_task
from artiplan.ros import convert
from artiplan.ros.node import callback_group, make_base, rejection, settings_of, spin
from artiplan.ros.settings import topic


@dataclass(frozen=True, slots=True)
class Record:
    """One perception received: the message, whether it became the belief, and why not."""

    state: Any
    accepted: bool
    report: tuple[str, ...]


class SceneKnowledge:
    """The knowledge base and its history, without ROS (the node wraps it)."""

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.history: list[Record] = []
        self.lock = threading.Lock()
        self.frame = formulation(kb.model).frame

    def update(self, msg: Any) -> Record:
        """Take one ``ObjectState``: the belief if every link was seen."""
        report: list[str] = []
        try:
            convert.check_object_state(msg, self.kb.obj.joints)
            seen = convert.orientations(msg)
            missing = [f"l{i}" for i, o in enumerate(seen, 1) if o is None]
            if missing:
                report.append(f"not seen: {', '.join(missing)}; the belief is kept")
            elif msg.source == 2:
                report.append("the simulator's truth is never a belief")
            else:
                thetas = [o for o in seen if o is not None]
                grid = self.kb.grid
                belief = self.frame.configuration(
                    [grid.nearest(r) for r in self.frame.readings(thetas)], grid)
                with self.lock:
                    self.kb.belief = belief
                report.append(f"belief {list(belief.relative_degrees())} (joint angles)")
        except convert.Rejected as exc:
            report.append(f"rejected: {exc}")
        record = Record(msg, report[0].startswith("belief"), tuple(report))
        with self.lock:
            self.history.append(record)
        return record

    def problem(self, model: str, variant: str) -> tuple[str, str, Configuration]:
        """The domain and problem PDDL from the belief now, in ``model``/``variant``."""
        with self.lock:
            kb = self.kb
            if model or variant:
                chosen = Model.parse(model) if model else kb.model
                kind = Variant(variant) if variant else kb.variant
                kb = KnowledgeBase(kb.obj, kb.grid, chosen, kb.goal, kb.belief, kind)
            domain, problem = kb.texts(kb.instance())
            return domain, problem, kb.belief


class KnowledgeNode(make_base()):  # type: ignore[misc]
    """The knowledge base as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("knowledge", namespace="/artiplan")
        self.settings = settings_of(self)
        self.active = False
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
        obj, grid = preset(s.preset).object(), Grid(s.step)
        # The task's goal, drawn as the world drew its task (the same seed).
        initial, goal = lying_task(obj, grid, random.Random(s.seed))
        self.scene = SceneKnowledge(KnowledgeBase(obj, grid, Model.parse(s.model), goal,
                                                  initial))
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

    def on_activate(self, state: Any) -> Any:
        self.active = True
        return super().on_activate(state)

    def on_deactivate(self, state: Any) -> Any:
        self.active = False
        return super().on_deactivate(state)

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
        response.success = False
        response.message = ("SPARQL needs the ontology knowledge base (artiplan.ontology), "
                            "which this build does not have")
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
    return spin(KnowledgeNode, args)
