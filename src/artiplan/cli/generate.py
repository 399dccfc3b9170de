"""``artiplan generate``: write domain.pddl, problem.pddl and instance.json for a task.

Three forms: a random instance (``MODEL --joints N --step DEG``), a whole suite
(``--suite paper|cap``, one subdirectory per instance), or the PDDL of an existing
instance file (``--from INSTANCE.json``).
"""

from __future__ import annotations

import argparse
from typing import Any

from artiplan.errors import InputError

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
    from artiplan.formulations import FORMULATIONS

    models = " or ".join(model.value for model in FORMULATIONS)
    parser.add_argument("model", nargs="?", help=f"a registered formulation: {models}")
    parser.add_argument("--joints", metavar="N", help="number of joints (= links), at least 1")
    parser.add_argument("--step", metavar="DEG", help="angle step δ in degrees; divides 360")
    parser.add_argument("--seed", metavar="S", help="random seed (default 1)")
    parser.add_argument("--variant", metavar="V", help="paper or exact (default exact; see README)")
    parser.add_argument("--suite", metavar="NAME", help="paper or cap: a whole grid of tasks")
    parser.add_argument(
        "--from", dest="source", metavar="INSTANCE.json", help="write the PDDL of this instance"
    )
    parser.add_argument("-o", "--output", metavar="DIR", required=True, help="output directory")
    parser.set_defaults(func=run)


def _integer(text: str | None, option: str) -> int:
    if text is None:
        raise InputError(f"{option} is required with a model")
    try:
        return int(text)
    except ValueError:
        raise InputError(f"{option} must be a whole number, got {text!r}") from None


def run(args: argparse.Namespace) -> int:
    """Generate and write; prints one line per directory written."""
    from dataclasses import replace

    from artiplan.formulations import FORMULATIONS, Model, Variant
    from artiplan.instances import (
        cap_suite,
        generate_instance,
        load_instance,
        paper_suite,
        write_instance_files,
        write_suite,
    )

    forms = [x for x in (args.model, args.suite, args.source) if x is not None]
    if len(forms) != 1:
        models = "|".join(model.value for model in FORMULATIONS)
        raise InputError(f"give exactly one of: a model ({models}), --suite, --from")
    variant = Variant.parse(args.variant) if args.variant is not None else None
    if args.suite is not None:
        if args.suite not in SUITES:
            raise InputError(f"unknown suite {args.suite!r} (known: {', '.join(SUITES)})")
        if args.joints is not None or args.step is not None or args.seed is not None:
            raise InputError("--joints, --step and --seed do not apply to --suite")
        make = paper_suite if args.suite == "paper" else cap_suite
        paths = write_suite(make(variant or Variant.EXACT), args.output)
        print(f"wrote {len(paths)} instances of suite {args.suite} under {args.output}")
        return 0
    if args.source is not None:
        if args.joints is not None or args.step is not None or args.seed is not None:
            raise InputError("--joints, --step and --seed do not apply to --from")
        instance = load_instance(args.source)
        if variant is not None and variant is not instance.variant:
            # Keep generated names truthful: conditional-paper-… becomes conditional-exact-….
            old = f"{instance.model.value}-{instance.variant.value}-"
            name = instance.name
            if name.startswith(old):
                name = f"{instance.model.value}-{variant.value}-{name[len(old) :]}"
            instance = replace(instance, variant=variant, name=name)
    else:
        model = Model.parse(args.model)
        instance = generate_instance(
            model,
            _integer(args.joints, "--joints"),
            _integer(args.step, "--step"),
            _integer(args.seed if args.seed is not None else "1", "--seed"),
            variant or Variant.EXACT,
        )
    directory = write_instance_files(instance, args.output)
    print(f"wrote {directory}/{{domain.pddl,problem.pddl,instance.json}} ({instance.name})")
    return 0
