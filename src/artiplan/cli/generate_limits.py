"""``artiplan generate``'s joint limits and ropes (docs/explanation/joint-limits.md, "Ropes"):
``--limits PRESET [--encoding NAME]`` for a model or ``--from``, and
``rope --links N --step DEG --shape NAME``."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from artiplan import values
from artiplan.errors import InputError
from artiplan.model.limits import LimitPreset

if TYPE_CHECKING:
    from artiplan.instances import Instance


def add_arguments(parser: Any) -> None:
    """The options for limits and ropes."""
    parser.add_argument("--limits", metavar="PRESET",
                        help="joint limits: free (default), wooden, stiff-cable or rope")
    parser.add_argument("--encoding", metavar="NAME",
                        help="how the PDDL states joint limits: bends (conditional default), "
                             "neighbour, derived or derived-bends (conditional), "
                             "within-limit (basic)")
    parser.add_argument("--links", metavar="N", help="rope: number of links, 20 to 200")
    parser.add_argument("--shape", metavar="NAME",
                        help="rope: goal shape straight, u, s, zigzag, circle or spiral")


def is_rope(args: argparse.Namespace) -> bool:
    """Whether the command asks for a rope; rope options elsewhere are an error."""
    if args.model is not None and args.model.strip().lower() == "rope":
        return True
    if args.links is not None or args.shape is not None:
        raise InputError("--links and --shape are for a rope (artiplan generate rope …)")
    return False


def preset(args: argparse.Namespace) -> LimitPreset | None:
    """The ``--limits`` preset (None if not given); ``--encoding`` needs one."""
    limits = LimitPreset.parse(args.limits) if args.limits is not None else None
    if args.encoding is not None and limits in (None, LimitPreset.FREE):
        raise InputError("--encoding needs --limits (or a rope)")
    return limits


def limited(instance: Instance, limits: LimitPreset, encoding: str | None,
            source: str | None = None) -> Instance:
    """``instance`` with the joint limits of ``limits``; its initial and goal must keep them
    (else an error naming ``source``). A generated name gains the preset
    (conditional-exact-j05-… → conditional-exact-wooden-j05-…)."""
    from dataclasses import replace

    prefix = f"{instance.model.value}-{instance.variant.value}-"
    name = instance.name
    if limits is not LimitPreset.FREE and name.startswith(prefix + "j"):
        name = f"{prefix}{limits.value}-{name[len(prefix):]}"
    try:
        return replace(instance, name=name,
                       limits=limits.limits(instance.obj.joints, instance.grid, encoding))
    except InputError as exc:
        raise InputError(exc.message, file=source) from None


def rope(args: argparse.Namespace, integer: Any) -> Instance:
    """The rope that ``rope --links N --step DEG --shape NAME [--seed S]`` describes."""
    from artiplan.formulations import Model, Variant
    from artiplan.instances.rope import Shape, generate_rope
    from artiplan.instances.size import check_task_size
    from artiplan.model import Grid

    for option, value in (("--joints", args.joints), ("--suite", args.suite),
                          ("--from", args.source), ("--variant", args.variant),
                          ("--limits", args.limits)):
        if value is not None:
            raise InputError(f"{option} does not apply to a rope (it has the rope limits, "
                             "the exact variant and --links)")
    if args.shape is None:
        raise InputError("--shape is required with rope")
    shape = Shape.parse(args.shape)
    links = integer(args.links, "--links", values.count)
    step = integer(args.step, "--step", values.angle_step)
    # A rope is a conditional task like any other: the same guard as generate's models.
    check_task_size(Model.CONDITIONAL, Variant.EXACT, links, step, force=args.force,
                    bends=LimitPreset.ROPE.limits(links, Grid(step), args.encoding))
    return generate_rope(links, step, shape,
                         integer(args.seed if args.seed is not None else "1", "--seed",
                                 values.whole),
                         encoding=args.encoding)
