"""The 3D grid (docs/explanation/spatial.md): both 3D models at δ = 90°, j* 2..8,
with the optimum computed in this process where a method exists (per-joint distances for
``basic3d``, breadth-first search for ``conditional3d`` up to 4 joints:
:mod:`artiplan.exact.spatial`). The experiment is named per j* (``3d-j04``) so that the
summary has one row per model and j*."""

from __future__ import annotations

from artiplan.bench.grids.cell import ExtensionGrid, GridCell, GridSize
from artiplan.bench.spec import RunKey

JOINTS = tuple(range(2, 9))
QUICK = (2, 3)
MODELS = ("basic3d", "conditional3d")


def cells(size: GridSize) -> list[GridCell]:
    """Every (model, j*, seed) 3D instance, its PDDL and its optimum where it is known."""
    from artiplan.exact.spatial import spatial_optimum
    from artiplan.formulations import Model
    from artiplan.instances import generate_spatial_instance, task_texts

    joints = QUICK if size.quick else JOINTS
    seeds = (1,) if size.quick else size.seeds
    result = []
    for model in MODELS:
        for count in joints:
            for seed in seeds:
                instance = generate_spatial_instance(Model(model), count, seed)
                optimum = spatial_optimum(instance)
                domain, problem = task_texts(instance)
                key = RunKey(f"3d-j{count:02d}", model, "exact", count, 90, seed, "")
                result.append(GridCell(key, instance.name, domain, problem, instance.to_json(),
                                       optimum.length if optimum else None))
    return result


def panel(key: RunKey) -> tuple[str, int | str]:
    """One panel per 3D model, j* along x."""
    return f"{key.model} (δ = 90°)", key.joints


GRID = ExtensionGrid(
    title="Multi-dimensional joints (3D)",
    notes=("Instances: `artiplan generate basic3d|conditional3d --joints N --seed S`. "
           "Optimum (computed before the sweep): per-joint distances (basic3d), breadth-first "
           "search (conditional3d, j* ≤ 4); `exact` refuses 3D tasks (its moves commute, "
           "quarter turns do not)."),
    cells=cells,
    planners=("builtin", "fd-lama-first", "bfws"),
    panel=panel,
)
