"""``artiplan kb``: the scene knowledge base (an OWL ontology on disk) from a shell.

  artiplan kb init TASK_DIR|INSTANCE.json -o KB      make one (perception 0: the task's
                                                     initial configuration)
  artiplan kb add KB PERCEPTION.json …               check and add perceptions
  artiplan kb query KB 'SPARQL' [--json]             a table (or JSON rows)
  artiplan kb history KB [--json]                    every perception, in order
  artiplan kb export KB --format turtle|xml -o FILE  the ontology and the scene
                                  [--reason]         (with its OWL 2 RL closure)
  artiplan kb problem KB --model M -o problem.pddl   the PDDL problem, by SPARQL

Exit codes: 0 done; 1 ``add``: a perception was refused (its report on stdout, the belief
unchanged, the refusal kept in the history), ``export --reason``: the reasoner found the
scene inconsistent with the ontology (listed on stderr); 2 bad input: a missing or malformed file, a
corrupted knowledge base (never replaced), a query that does not parse (one line on
stderr). The perception JSON is described in docs/ontology.md.
"""

from __future__ import annotations

import argparse
import datetime
import decimal
import json
import sys
from pathlib import Path
from typing import Any

_PREFIXES = {"http://artiplan.org/ontology#": "ap:", "http://artiplan.org/scene#": "scene:"}


def add_parser(subparsers: Any) -> None:
    """Register ``kb`` and its commands."""
    parser = subparsers.add_parser(
        "kb",
        help="the scene knowledge base (OWL ontology): init, add, query, history, export, "
             "problem",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    commands = parser.add_subparsers(dest="kb_command", metavar="COMMAND", required=True)
    init = commands.add_parser("init", help="make a knowledge base from a task")
    init.add_argument("task", help="a task directory (artiplan generate) or an instance.json")
    init.add_argument("-o", "--output", required=True, help="the knowledge-base file")
    init.add_argument("--force", action="store_true", help="replace an existing file")
    init.set_defaults(func=_init)
    add = commands.add_parser("add", help="check and add perceptions (exit 1 if refused)")
    add.add_argument("kb", help="knowledge-base file")
    add.add_argument("perceptions", nargs="+", help="perception JSON files, in order")
    add.set_defaults(func=_add)
    query = commands.add_parser("query", help="run a SPARQL query (prefixes ap:, scene:, "
                                              "rdf:, rdfs:, owl:, xsd: predefined)")
    query.add_argument("kb", help="knowledge-base file")
    query.add_argument("sparql", help="a SPARQL SELECT, ASK or CONSTRUCT query")
    query.add_argument("--json", action="store_true", help="JSON rows instead of a table")
    query.set_defaults(func=_query)
    history = commands.add_parser("history", help="every perception received, in order")
    history.add_argument("kb", help="knowledge-base file")
    history.add_argument("--json", action="store_true", help="JSON instead of a table")
    history.set_defaults(func=_history)
    export = commands.add_parser("export", help="write the ontology and the scene")
    export.add_argument("kb", help="knowledge-base file")
    export.add_argument("--format", choices=("turtle", "xml"), default="turtle",
                        help="Turtle or RDF/XML (default turtle)")
    export.add_argument("--reason", action="store_true",
                        help="add the OWL 2 RL closure (owlrl); exit 1 if inconsistent")
    export.add_argument("-o", "--output", required=True, help="output file ('-': stdout)")
    export.set_defaults(func=_export)
    problem = commands.add_parser("problem", help="the PDDL problem of the belief, by SPARQL")
    problem.add_argument("kb", help="knowledge-base file")
    problem.add_argument("--model", help="basic or conditional (default: the task's)")
    problem.add_argument("--variant", help="paper or exact (default: the task's)")
    problem.add_argument("--name", help="the problem's name (default: the task's)")
    problem.add_argument("-o", "--output", required=True, help="output file ('-': stdout)")
    problem.set_defaults(func=_problem)


def _init(args: argparse.Namespace) -> int:
    from artiplan.errors import InputError
    from artiplan.instances import Instance, load_task
    from artiplan.ontology import SceneKB

    task = Path(args.task)
    path = task / "instance.json" if task.is_dir() else task
    instance = load_task(path)
    if not isinstance(instance, Instance):
        raise InputError(f"the {instance.model.value} model (3D) is not covered by the "
                         "knowledge base: its orientations are planar", file=str(path))
    kb = SceneKB.create(instance, args.output, force=args.force)
    kb.close()
    print(f"wrote {args.output} ({instance.name}: {instance.obj.joints} links, "
          f"{instance.model.value} {instance.variant.value}; perception 0 from the task)")
    return 0


def _add(args: argparse.Namespace) -> int:
    from artiplan.fileio import read_text
    from artiplan.ontology import SceneKB, perception_from_json

    # Every file is read and parsed before the first is added: a malformed one adds none.
    perceptions = [perception_from_json(read_text(p, "perception file"), p)
                   for p in args.perceptions]
    kb = SceneKB.open(args.kb)
    refused = 0
    try:
        for path, perception in zip(args.perceptions, perceptions, strict=True):
            result = kb.perceive(perception)
            refused += not result.accepted
            print(f"{path}: {result.report()}")
    finally:
        kb.close()
    return 1 if refused else 0


def _shown(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, datetime.datetime):
        return value.isoformat()
    text = str(value)
    for namespace, prefix in _PREFIXES.items():
        if text.startswith(namespace):
            return prefix + text[len(namespace):]
    return text


def _json_value(value: object) -> object:
    if isinstance(value, decimal.Decimal):
        return float(value)
    if isinstance(value, datetime.datetime):
        return value.isoformat()
    return value


def _table(columns: tuple[str, ...], rows: list[tuple[object, ...]]) -> str:
    cells = [list(columns), *[[_shown(v) for v in row] for row in rows]]
    widths = [max(len(r[k]) for r in cells) for k in range(len(columns))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
             for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + f"\n({len(rows)} rows)\n"


def _query(args: argparse.Namespace) -> int:
    from artiplan.ontology import SceneKB

    kb = SceneKB.open(args.kb, writable=False)
    result = kb.query(args.sparql)
    if args.json:
        rows = [dict(zip(result.columns, map(_json_value, row), strict=True))
                for row in result.rows]
        sys.stdout.write(json.dumps({"columns": list(result.columns), "rows": rows},
                                    indent=2) + "\n")
    else:
        sys.stdout.write(_table(result.columns, list(result.rows)))
    return 0


def _history(args: argparse.Namespace) -> int:
    from artiplan.ontology import SceneKB

    entries = SceneKB.open(args.kb, writable=False).history()
    if args.json:
        sys.stdout.write(json.dumps([{
            "sequence": e.sequence, "time": e.time, "source": e.source,
            "accepted": e.accepted, "seen": e.seen, "report": e.report,
        } for e in entries], indent=2) + "\n")
        return 0
    columns = ("sequence", "time", "source", "verdict", "seen", "report")
    rows: list[tuple[object, ...]] = [
        (e.sequence, e.time, e.source, "accepted" if e.accepted else "refused", e.seen,
         e.report) for e in entries]
    sys.stdout.write(_table(columns, rows))
    return 0


def _export(args: argparse.Namespace) -> int:
    from pyoxigraph import RdfFormat

    from artiplan.fileio import write_output
    from artiplan.ontology import SceneKB

    kind = RdfFormat.TURTLE if args.format == "turtle" else RdfFormat.RDF_XML
    kb = SceneKB.open(args.kb, writable=False)
    if not args.reason:
        write_output(args.output, kb.export(kind))
        return 0
    from artiplan.ontology.reasoning import owl_rl_closure

    closure = owl_rl_closure(kb.export(RdfFormat.TURTLE))
    data = closure.graph.serialize(format="turtle" if args.format == "turtle" else "xml")
    write_output(args.output, data)
    print(f"OWL 2 RL closure: {closure.inferred} triples inferred, "
          f"{len(closure.errors)} inconsistencies", file=sys.stderr)
    for error in closure.errors:
        print(f"  {error}", file=sys.stderr)
    return 1 if closure.errors else 0


def _problem(args: argparse.Namespace) -> int:
    from artiplan.fileio import write_output
    from artiplan.formulations import Model, Variant
    from artiplan.instances.instance import check_instance_name
    from artiplan.ontology import SceneKB

    model = Model.parse(args.model) if args.model else None
    variant = Variant.parse(args.variant) if args.variant else None
    if args.name is not None:
        check_instance_name(args.name)
    kb = SceneKB.open(args.kb, writable=False)
    write_output(args.output, kb.problem_text(model, variant, args.name))
    return 0
