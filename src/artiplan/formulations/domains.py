"""Domain PDDL for the basic (Fig. 3) and conditional (Fig. 5) formulations, both variants.

``decrease-angle`` mirrors ``increase-angle`` with ``(angle-before ?a2 ?a1)`` (and
``?a4 ?a3`` in the conditional effect), as the paper describes in words.

The exact conditional variant is Fig. 5 with the smallest change that makes every ground
operator move exactly the links that physically move: the ``forall`` loses
``(not (= ?js ?joint))``, the direct effect on ``?joint`` goes, the problem lists the self
facts ``(affected j_i l_i j_i)``, and ``(not (= ?link1 l0))`` stops the table turning.
The basic formulation needs no change (see :mod:`artiplan.formulations.semantics`).
"""

from __future__ import annotations

from artiplan.formulations.kinds import Model, Variant, domain_name

_HEADER = {
    Model.BASIC: (
        "; basic formulation (Fig. 3): (angle-joint ?a j_i) is the RELATIVE joint angle\n"
        "; theta(l_i) - theta(l_{i-1}). A step on ?joint j_i means: hold l_{i-1} (the table\n"
        "; for j1) and turn l_i ... l_n by one step, whichever link ?link1 names.\n"
    ),
    Model.CONDITIONAL: (
        "; conditional formulation (Fig. 5): (angle-joint ?a j_i) is the ABSOLUTE orientation\n"
        "; of l_i. ?link1 turns about ?joint while ?link2 is held; (affected ?js ?link1 ?joint)\n"
        "; lists the joints whose link orientation that rotation changes.\n"
    ),
}

_VARIANT_NOTE = {
    (Model.BASIC, Variant.PAPER): "; paper variant: Fig. 3 literally.\n",
    (Model.BASIC, Variant.EXACT): (
        "; exact variant: identical to the paper's operators; the gripper rule above makes\n"
        "; every ground operator exact.\n"
    ),
    (Model.CONDITIONAL, Variant.PAPER): (
        "; paper variant: Fig. 5 literally (turning the upstream side also changes ?joint,\n"
        "; and the hidden link l0 may turn).\n"
    ),
    (Model.CONDITIONAL, Variant.EXACT): (
        "; exact variant: no direct effect on ?joint, no (not (= ?js ?joint)) in the forall,\n"
        "; self facts (affected j_i l_i j_i) in the problem, and l0 never turns.\n"
    ),
}


def _requirements(model: Model) -> str:
    base = ":strips :typing :equality :negative-preconditions"
    if model is Model.CONDITIONAL:
        base += " :conditional-effects"
    return f"(:requirements {base})"


def _predicates(model: Model) -> str:
    lines = [
        "  (:predicates",
        "    (connected ?joint - joint ?link - link)",
        "    (angle-joint ?angle - angle ?joint - joint)",
    ]
    if model is Model.CONDITIONAL:
        lines.append("    (angle-before ?a1 - angle ?a2 - angle)")
        lines.append("    (affected ?j1 - joint ?l - link ?j2 - joint))")
    else:
        lines.append("    (angle-before ?a1 - angle ?a2 - angle))")
    return "\n".join(lines)


def _action(model: Model, variant: Variant, name: str, increase: bool) -> str:
    before = "?a1 ?a2" if increase else "?a2 ?a1"
    before_js = "?a3 ?a4" if increase else "?a4 ?a3"
    exact = model is Model.CONDITIONAL and variant is Variant.EXACT
    pre = [
        "      (connected ?joint ?link1)",
        "      (connected ?joint ?link2)",
        "      (not (= ?link1 ?link2))",
    ]
    if exact:
        pre.append("      (not (= ?link1 l0))")
    pre += [
        "      (angle-joint ?a1 ?joint)",
        f"      (angle-before {before}))",
    ]
    eff: list[str] = []
    if not exact:
        eff += [
            "      (not (angle-joint ?a1 ?joint))",
            "      (angle-joint ?a2 ?joint)" + ("))" if model is Model.BASIC else ""),
        ]
    if model is Model.CONDITIONAL:
        cond = ["            (affected ?js ?link1 ?joint)"]
        if not exact:
            cond.append("            (not (= ?js ?joint))")
        cond += [
            "            (angle-joint ?a3 ?js)",
            f"            (angle-before {before_js}))",
        ]
        eff += [
            "      (forall (?js - joint ?a3 ?a4 - angle)",
            "        (when (and",
            *cond,
            "          (and",
            "            (not (angle-joint ?a3 ?js))",
            "            (angle-joint ?a4 ?js))))))",
        ]
    return "\n".join(
        [
            f"  (:action {name}",
            "    :parameters (?link1 ?link2 - link ?joint - joint ?a1 ?a2 - angle)",
            "    :precondition (and",
            *pre,
            "    :effect (and",
            *eff,
        ]
    )


def domain_pddl(model: Model, variant: Variant) -> str:
    """The domain file text for ``model`` and ``variant`` (deterministic)."""
    parts = [
        f"; artiplan domain: model={model.value} variant={variant.value}\n",
        _HEADER[model],
        _VARIANT_NOTE[(model, variant)],
        f"(define (domain {domain_name(model, variant)})\n",
        f"  {_requirements(model)}\n",
        "  (:types link joint angle)\n",
    ]
    if model is Model.CONDITIONAL and variant is Variant.EXACT:
        parts.append("  (:constants l0 - link)\n")
    parts.append(_predicates(model) + "\n")
    parts.append(_action(model, variant, "increase-angle", increase=True) + "\n")
    parts.append(_action(model, variant, "decrease-angle", increase=False) + ")\n")
    return "".join(parts)
