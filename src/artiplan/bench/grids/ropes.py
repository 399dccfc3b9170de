"""The rope grid (docs/explanation/ropes.md): the conditional model with rope limits (±δ), every
goal shape, at the scale targets 50 links × 30° and 100 links × 45°, in the four limit encodings
of the conditional model (the ``variant`` column names the encoding)."""

from __future__ import annotations

from artiplan.bench.grids.cell import ExtensionGrid, GridCell, GridSize
from artiplan.bench.spec import RunKey

SIZES = ((50, 30), (100, 45))
QUICK = ((20, 90),)
QUICK_SHAPES = ("straight", "u")
ENCODINGS = ("bends", "neighbour", "derived", "derived-bends")


def cells(size: GridSize) -> list[GridCell]:
    """Every (shape, links, δ, seed) rope, generated and written as PDDL."""
    from artiplan.formulations import formulation_of
    from artiplan.instances.rope import Shape, generate_rope

    sizes = QUICK if size.quick else SIZES
    shapes = [Shape(s) for s in QUICK_SHAPES] if size.quick else list(Shape)
    encodings = ENCODINGS[:1] if size.quick else ENCODINGS
    seeds = (1,) if size.quick else size.seeds
    result = []
    for seed in seeds:
        for links, step in sizes:
            for shape in shapes:
                for encoding in encodings:
                    rope = generate_rope(links, step, shape, seed, encoding=encoding)
                    made = formulation_of(rope)
                    key = RunKey(f"rope-{shape.value}", rope.model.value, encoding, links, step,
                                 seed, "")
                    result.append(GridCell(key, f"{rope.name}-{encoding}", made.domain_text(),
                                           made.problem_text(rope), rope.to_json()))
    return result


def panel(key: RunKey) -> tuple[str, int | str]:
    """One panel per rope size and encoding, the shapes along x."""
    return (f"{key.joints} links, δ = {key.step}°, {key.variant}",
            key.experiment.removeprefix("rope-"))


GRID = ExtensionGrid(
    title="Ropes",
    notes=("Instances: `artiplan generate rope --links N --step DEG --shape NAME` (seed 1): "
           "a random walk within the rope limits to the shape. Targets (builtin): 50 links at "
           "30° solved in ≤ 60 s, 100 links at 45° solved."),
    cells=cells,
    planners=("builtin", "fd-lama-first"),
    panel=panel,
    x_label="goal shape",
)
