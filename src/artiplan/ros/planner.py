"""The ``planner`` node: the paper's "planner as a ROS service" (``/artiplan/plan``).

Any registered planner (:data:`artiplan.engines.registry.PLANNERS`: the built-in search,
the exact solver, and the command planners — Probe, Madagascar, Fast Downward, … — where
installed) plans the PDDL in the request, or, when the request carries none, the problem
the knowledge node generates now. Each step comes back with the physical rotation it
means for the object (joint, side, signed degrees, links turned and held).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

from artiplan.engines import registry
from artiplan.engines.protocol import Limits, Status
from artiplan.errors import ArtiplanError
from artiplan.formulations import Model, formulation
from artiplan.robot.dispatch import Manipulation
from artiplan.robot.scene import preset
from artiplan.ros import convert
from artiplan.ros.node import NodeLost, call, callback_group, make_base, settings_of, spin
from artiplan.ros.settings import topic

#: Status → the ``Plan`` response's constants.
STATUS_CODES = {
    Status.SOLVED: 0,
    Status.UNSOLVABLE: 1,
    Status.TIMEOUT: 2,
    Status.MEMOUT: 3,
    Status.UNSUPPORTED: 4,
    Status.ERROR: 5,
}
STATUSES = {code: status for status, code in STATUS_CODES.items()}


class PlannerNode(make_base()):  # type: ignore[misc]
    """The planning service as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("planner", namespace="/artiplan")
        self.settings = settings_of(self)
        self.obj = preset(self.settings.preset).object()

    def on_configure(self, state: Any) -> Any:
        from artiplan_interfaces.srv import GetProblem, Plan
        from rclpy.lifecycle import TransitionCallbackReturn

        self.GetProblem = GetProblem
        g = callback_group()
        self.problems = self.create_client(GetProblem, topic("knowledge/problem"),
                                           callback_group=g)
        self.create_service(Plan, topic("plan"), self._on_plan, callback_group=g)
        # The node's own planner is made when configured, not on the first request, and
        # plans a one-step task once: what a first plan loads (parser, grounding, search)
        # is then loaded while the nodes come up, not while the first task waits.
        self.default = registry.create(self.settings.planner)
        self._warm_up()
        return TransitionCallbackReturn.SUCCESS

    def _warm_up(self) -> None:
        from artiplan.instances.instance import Instance
        from artiplan.model import Configuration, Grid

        grid, model = Grid(self.settings.step), Model.parse(self.settings.model)
        straight = [0] * self.obj.joints
        turned = [1, *straight[1:]]
        task = Instance("warm-up", self.obj, grid, Configuration.from_relative(straight, grid),
                        Configuration.from_relative(turned, grid), model)
        made = formulation(model)
        with tempfile.TemporaryDirectory(prefix="artiplan-plan-") as tmp:
            d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
            d.write_text(made.domain_text(), encoding="utf-8")
            p.write_text(made.problem_text(task), encoding="utf-8")
            try:
                self.default.solve(d, p, Limits(cpu_seconds=30.0))
            except ArtiplanError as exc:  # a planner that cannot: its first task will say
                self.get_logger().warning(f"warm-up plan: {exc}")

    def _on_plan(self, request: Any, response: Any) -> Any:
        response.status = STATUS_CODES[Status.ERROR]
        response.planner = request.planner or self.settings.planner
        if not self.active:
            response.message = "the planner is not active"
            return response
        try:
            self._plan(request, response)
        except (ArtiplanError, ValueError) as exc:
            response.message = str(exc)
        return response

    def _plan(self, request: Any, response: Any) -> None:
        from artiplan_interfaces.msg import PlanStep

        name = response.planner
        if name not in registry.PLANNERS:
            raise convert.Rejected(f"unknown planner {name!r} (known: "
                                   f"{', '.join(registry.planner_names())})")
        model = Model.parse(request.model or self.settings.model)
        domain, problem = request.domain_pddl, request.problem_pddl
        if not domain or not problem:
            answer = call(self.problems, self.GetProblem.Request(model=model.value),
                          self.settings.timeout, "knowledge/problem")
            if not answer.success:
                raise NodeLost(f"knowledge/problem: {answer.message}")
            domain, problem = answer.domain_pddl, answer.problem_pddl
        cpu = request.cpu_seconds if request.cpu_seconds > 0 else 60.0
        limits = Limits(cpu_seconds=cpu, memory_mb=request.memory_mb or None)
        start = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="artiplan-plan-") as tmp:
            d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
            d.write_text(domain, encoding="utf-8")
            p.write_text(problem, encoding="utf-8")
            chosen = self.default if name == self.settings.planner else registry.create(name)
            result = chosen.solve(d, p, limits)
        response.planning_time = time.perf_counter() - start
        response.status = STATUS_CODES.get(result.status, STATUS_CODES[Status.ERROR])
        response.planner, response.message = result.planner, result.message
        response.domain_pddl, response.problem_pddl = domain, problem
        made = formulation(model)
        for index, step in enumerate(result.plan or ()):
            try:
                m: Manipulation | None = Manipulation.of(made.physical_rotation(self.obj, step))
            except ArtiplanError:
                m = None  # a step of another domain: no rotation of this object
            response.steps.append(convert.plan_step(PlanStep, index, step, m,
                                                    step_deg=self.settings.step))


def main(args: list[str] | None = None) -> int:
    """Run the planner node in this process."""
    return spin(PlannerNode, args)
