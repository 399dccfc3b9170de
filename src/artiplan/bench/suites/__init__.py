"""The benchmark suites, by name: ``artiplan bench NAME`` for each entry of :data:`SUITES`.

A suite is one module here (an options dataclass and ``run(options, log) -> str``) plus one
line below; the CLI derives the sub-command and its options from the entry.
"""

from __future__ import annotations

from typing import Any

from artiplan.bench.options import Suite
from artiplan.bench.suites import (
    cap,
    exact,
    extensions,
    ipc,
    kb,
    paper,
    physics,
    planner,
    planners,
    ros,
    teriyaki,
    validator,
)

#: Suite name -> the suite. Add one line per suite.
SUITES: dict[str, Suite[Any]] = {
    "paper": Suite("the paper's experiments E1-E4: results, report, figures",
                   paper.PaperOptions, paper.run),
    "cap": Suite("the 3..14 links x 2..36 orientations capability grid",
                 cap.CapOptions, cap.run),
    "teriyaki": Suite("our planners on the authors' data set, vs Probe",
                      teriyaki.TeriyakiOptions, teriyaki.run),
    "exact": Suite("the exact solver's DP at up to 5000 joints, vs plain Python",
                   exact.ExactOptions, exact.run),
    "validator": Suite("our validator vs VAL, our parser vs pddl",
                       validator.ValidatorOptions, validator.run),
    "planner": Suite("builtin planner vs FD lama-first: grids, grounding",
                     planner.PlannerOptions, planner.run),
    "planners": Suite("every usable planner, ratios to one, same run",
                      planners.PlannersOptions, planners.run),
    "ipc": Suite("builtin vs FD lama-first on a directory of classical tasks, VAL-checked",
                 ipc.IpcOptions, ipc.run),
    "spatial": Suite("3D chains at 90 degrees: bench extensions --grids spatial",
                     extensions.SpatialOptions, extensions.run),
    "physics": Suite("the physics backend: reach per arm model, perception, loop figures",
                     physics.PhysicsOptions, physics.run),
    "ros": Suite("the same trials through the ROS 2 nodes and in process: success, wall, latency",
                 ros.RosOptions, ros.run),
    "kb": Suite("the ontology knowledge base: accept a perception, problem by SPARQL",
                kb.KbOptions, kb.run),
    "extensions": Suite("beyond the paper: joint limits, ropes, 3D; report, figures",
                        extensions.ExtensionsOptions, extensions.run),
}
