"""The joint-limits grid (docs/explanation/joint-limits.md): both planar models, presets wooden and
stiff-cable, j* 5..20, δ 90..30° (stiff-cable's ±30° allows a bend only at δ ≤ 30°), with
A* (admissible ``pmax``) as the optimal reference where it finishes. The conditional model
is written in both of its limit encodings; the ``variant`` column names the encoding (all
are the exact variant)."""

from __future__ import annotations

from artiplan.bench.grids.cell import ExtensionGrid, GridCell, GridSize, Reference
from artiplan.bench.spec import RunKey

JOINTS = (5, 10, 15, 20)
#: (preset, δ) pairs of the full grid; every δ leaves the preset at least one step.
PRESET_STEPS = (("wooden", 90), ("wooden", 60), ("wooden", 45), ("wooden", 30),
                ("stiff-cable", 30))
QUICK = (("wooden", 90, 4), ("stiff-cable", 30, 4))
#: (model, limit encoding) pairs.
FORMULATIONS = (("basic", "within-limit"), ("conditional", "bends"), ("conditional", "neighbour"))


def cells(size: GridSize) -> list[GridCell]:
    """Every (model, preset, δ, j*, seed) instance, generated and written as PDDL."""
    from artiplan.formulations import Model, formulation_of
    from artiplan.instances import generate_instance
    from artiplan.model.limits import LimitPreset

    plan = ([(p, s, j) for p, s, j in QUICK] if size.quick
            else [(p, s, j) for p, s in PRESET_STEPS for j in JOINTS])
    seeds = (1,) if size.quick else size.seeds
    result = []
    for seed in seeds:
        for model, encoding in FORMULATIONS:
            for preset, step, joints in plan:
                instance = generate_instance(Model(model), joints, step, seed,
                                             limits=LimitPreset(preset), encoding=encoding)
                made = formulation_of(instance)
                key = RunKey(f"limits-{preset}", model, encoding, joints, step, seed, "")
                result.append(GridCell(key, f"{instance.name}-{encoding}", made.domain_text(),
                                       made.problem_text(instance), instance.to_json()))
    return result


GRID = ExtensionGrid(
    title="Joint limits",
    notes=("Instances: the generator's limited sampling (docs/explanation/joint-limits.md), "
           "`artiplan generate MODEL --limits PRESET`. Optimum: `builtin --search astar` "
           "(admissible `pmax`), where it finished within its cutoff; `exact` refuses limited "
           "tasks."),
    cells=cells,
    planners=("builtin", "fd-lama-first", "bfws"),
    reference=Reference("builtin", (("search", "astar"),), "A* (pmax)"),
)
