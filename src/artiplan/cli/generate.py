"""``artiplan generate``: write domain.pddl, problem.pddl and instance.json for a task.

Four forms: a random instance (``MODEL --joints N --step DEG [--limits PRESET]``; a 3D
model takes ``--joints N --seed S`` at δ = 90°), a rope (``rope --links N --step DEG --shape
NAME``, :mod:`artiplan.cli.generate_limits`), a whole suite (``--suite paper|cap``, one
subdirectory per instance), or the PDDL of an existing instance file (``--from
INSTANCE.json``, optionally with ``--limits``).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from artiplan import values
from artiplan.cli import generate_limits
from artiplan.errors import InputError
from artiplan.model.limits import LimitPreset

if TYPE_CHECKING:
    from artiplan.formulations import Variant
    from artiplan.instances import AnyInstance, Instance

SUITES = ("paper", "cap")


def add_parser(subparsers: Any) -> None:
    """Register ``generate``."""
    parser = subparsers.add_parser(
        "generate",
        help="generate PDDL instances (one task, a suite, or from instance.json)",
        description=(
            "Write DIR/domain.pddl, DIR/problem.pddl and DIR/instance.json; with --suite, "
            "one such subdirectory per instance. Nothing is written if anything fails."
        ),
    )
    # Numbers are read as text and checked in run(), so that every bad value gets the
    # same one-line error instead of argparse's usage block.
    models = " or ".join(_model_names())
    parser.add_argument("model", nargs="?",
                        help=f"a registered formulation: {models}; or rope (see --shape)")
    parser.add_argument("--joints", metavar="N", help="number of joints (= links), at least 1")
    parser.add_argument("--step", metavar="DEG", help="angle step δ in degrees; divides 360")
    parser.add_argument("--seed", metavar="S", help="random seed (default 1)")
    parser.add_argument("--variant", metavar="V",
                        help="paper or exact (default exact; docs/explanation/models.md)")
    parser.add_argument("--suite", metavar="NAME", help="paper or cap: a whole grid of tasks")
    parser.add_argument(
        "--from", dest="source", metavar="INSTANCE.json", help="write the PDDL of this instance"
    )
    generate_limits.add_arguments(parser)
    parser.add_argument("-o", "--output", metavar="DIR", required=True, help="output directory")
    parser.add_argument("--force", action="store_true",
                        help="make a task beyond the size limit (docs/explanation/limits.md)")
    parser.set_defaults(func=run)


def _model_names() -> list[str]:
    from artiplan.formulations import FORMULATIONS, SPATIAL_FORMULATIONS

    return [*(m.value for m in FORMULATIONS), *(m.value for m in SPATIAL_FORMULATIONS)]


def _integer(text: str | None, option: str, parse: Callable[[str], int]) -> int:
    from artiplan.cli.values import checked

    if text is None:
        raise InputError(f"{option} is required with a model")
    return checked(parse, text, option)


def _generated(args: argparse.Namespace, variant: Variant | None,
               limits: LimitPreset | None) -> AnyInstance:
    """The random instance of a model (planar or 3D) that the options describe."""
    from artiplan.formulations import SPATIAL_FORMULATIONS, Model, Variant
    from artiplan.instances import SPATIAL_STEP, generate_instance, generate_spatial_instance
    from artiplan.instances.size import check_spatial_size, check_task_size
    from artiplan.model import Grid

    joints = _integer(args.joints, "--joints", values.count)
    seed = _integer(args.seed if args.seed is not None else "1", "--seed", values.whole)
    if args.model.strip().lower() in (m.value for m in SPATIAL_FORMULATIONS):
        if variant is not None:
            raise InputError("--variant does not apply to a 3D model (it has one meaning)")
        if limits is not None:
            raise InputError("--limits does not apply to a 3D model")
        step = _integer(args.step if args.step is not None else str(SPATIAL_STEP), "--step",
                        values.whole)
        spatial = Model.parse(args.model, spatial=True)
        check_spatial_size(spatial, joints, force=args.force)
        return generate_spatial_instance(spatial, joints, seed, step)
    model = Model.parse(args.model)
    step = _integer(args.step, "--step", values.angle_step)
    bends = (limits or LimitPreset.FREE).limits(joints, Grid(step), args.encoding)
    check_task_size(model, variant or Variant.EXACT, joints, step, force=args.force,
                    bends=bends)
    return generate_instance(model, joints, step, seed, variant or Variant.EXACT,
                             limits=limits or LimitPreset.FREE, encoding=args.encoding)


def _renamed(instance: Instance, variant: Variant) -> Instance:
    """``instance`` in another variant; generated names stay truthful
    (conditional-paper-… becomes conditional-exact-…)."""
    from dataclasses import replace

    old = f"{instance.model.value}-{instance.variant.value}-"
    name = instance.name
    if name.startswith(old):
        name = f"{instance.model.value}-{variant.value}-{name[len(old) :]}"
    return replace(instance, variant=variant, name=name)


def run(args: argparse.Namespace) -> int:
    """Generate and write; prints one line per directory written."""
    from artiplan.formulations import Variant
    from artiplan.instances import (
        SpatialInstance,
        cap_suite,
        load_task,
        paper_suite,
        write_instance_files,
        write_suite,
    )
    from artiplan.instances.size import check_instance_size

    if generate_limits.is_rope(args):
        rope = generate_limits.rope(args, _integer)
        directory = write_instance_files(rope, args.output)
        print(f"wrote {directory}/{{domain.pddl,problem.pddl,instance.json}} ({rope.name})")
        return 0
    forms = [x for x in (args.model, args.suite, args.source) if x is not None]
    if len(forms) != 1:
        raise InputError(f"give exactly one of: a model ({'|'.join(_model_names())}), "
                         "--suite, --from")
    variant = Variant.parse(args.variant) if args.variant is not None else None
    limits = generate_limits.preset(args)
    if args.suite is not None:
        if limits is not None:
            raise InputError("--limits does not apply to --suite")
        if args.suite not in SUITES:
            raise InputError(f"unknown suite {args.suite!r} (known: {', '.join(SUITES)})")
        if args.joints is not None or args.step is not None or args.seed is not None:
            raise InputError("--joints, --step and --seed do not apply to --suite")
        make = paper_suite if args.suite == "paper" else cap_suite
        paths = write_suite(make(variant or Variant.EXACT), args.output)
        print(f"wrote {len(paths)} instances of suite {args.suite} under {args.output}")
        return 0
    instance: AnyInstance
    if args.source is not None:
        if args.joints is not None or args.step is not None or args.seed is not None:
            raise InputError("--joints, --step and --seed do not apply to --from")
        instance = load_task(args.source)
        check_instance_size(instance, force=args.force)
        if variant is not None and isinstance(instance, SpatialInstance):
            raise InputError("--variant does not apply to a 3D instance (it has one meaning)")
        if variant is not None and not isinstance(instance, SpatialInstance):
            instance = _renamed(instance, variant) if variant is not instance.variant else instance
        if limits is not None and isinstance(instance, SpatialInstance):
            raise InputError("--limits does not apply to a 3D instance")
        if limits is not None and not isinstance(instance, SpatialInstance):
            instance = generate_limits.limited(instance, limits, args.encoding, args.source)
    else:
        instance = _generated(args, variant, limits)
    directory = write_instance_files(instance, args.output)
    print(f"wrote {directory}/{{domain.pddl,problem.pddl,instance.json}} ({instance.name})")
    return 0
