"""The docs cannot rot: their examples run, and the generated references cover the code.

``make test`` builds the site with ``mkdocs build --strict`` (links, pages, API references);
this module runs every shell and Python example of ``README.md`` and ``docs/`` that is not
marked long or a synopsis (``docs/hooks/examples.py`` finds them), checks the CLI reference
the site generates names every command and option, and that every exit code the command
can return is on the exit-code page.
"""

from __future__ import annotations

import argparse
import ast
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

from artiplan.cli.main import COMMANDS, build_parser

ROOT = Path(__file__).resolve().parents[2]
HOOKS = ROOT / "docs" / "hooks"
EXAMPLE_TIMEOUT = 180  # seconds; a runnable example takes a few on an idle machine


def _hook(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"docs_hook_{name}", HOOKS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while being made
    spec.loader.exec_module(module)
    return module


EXAMPLES = _hook("examples")
PAGES = sorted({e.page for e in EXAMPLES.all_examples(ROOT) if e.runs})


def _environment() -> dict[str, str]:
    """The environment of an example: this interpreter's ``artiplan`` first on PATH."""
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.pop("ARTIPLAN_DEBUG", None)
    return env


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES)
def test_the_examples_of_a_page_run(page: str, tmp_path: Path) -> None:
    """A page's examples run in order in one fresh directory, as a reader would type them."""
    (tmp_path / "tests").symlink_to(ROOT / "tests")  # `--corpus tests/fixtures/pddl`
    for example in (e for e in EXAMPLES.all_examples(ROOT) if e.page == page and e.runs):
        if example.language == "sh":
            command = ["bash", "-e", "-o", "pipefail", "-c", example.code]
        else:
            script = tmp_path / f"example_{example.line}.py"
            script.write_text(example.code, encoding="utf-8")
            command = [sys.executable, str(script)]
        done = subprocess.run(command, cwd=tmp_path, env=_environment(), capture_output=True,
                              text=True, timeout=EXAMPLE_TIMEOUT, check=False)
        where = f"{page}:{example.line}"
        assert done.returncode == 0, f"{where} exit {done.returncode}:\n{done.stderr[-2000:]}"
        assert "Traceback" not in done.stderr, f"{where}:\n{done.stderr[-2000:]}"


def test_examples_are_found_and_marked() -> None:
    text = (
        "```sh\nartiplan planners\n```\n"
        "<!-- example: long (an hour) -->\n```sh\nartiplan bench paper\n```\n"
        "<!-- example: synopsis -->\n```sh\nartiplan solve DOMAIN PROBLEM\n```\n"
        "```text\nnot an example\n```\n```python\nprint(1)\n```\n"
    )
    found = list(EXAMPLES.examples(text, "page.md"))
    assert [(e.line, e.language, e.mark) for e in found] == [
        (1, "sh", None), (5, "sh", "long"), (9, "sh", "synopsis"), (15, "python", None)]
    assert found[1].reason == "an hour" and found[1].code == "artiplan bench paper\n"
    page = EXAMPLES.examples_page(found)
    assert "an hour" in page and "runs 2 of the 4" in page and "DOMAIN" not in page


def test_the_runnable_examples_cover_the_tutorial_and_the_front_door() -> None:
    assert {"README.md", "docs/tutorials/first-plan.md", "docs/how-to/unified-planning.md"} \
        <= set(PAGES)
    long = [e for e in EXAMPLES.all_examples(ROOT) if e.mark == "long"]
    assert all(e.reason for e in long), "a long example must say why it is not run"


def _parsers(parser: argparse.ArgumentParser, title: str) \
        -> list[tuple[str, argparse.ArgumentParser]]:
    found = [(title, parser)]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                found.extend(_parsers(sub, f"{title} {name}"))
    return found


def test_the_cli_reference_names_every_command_and_option() -> None:
    parser = build_parser()
    page = _hook("cli_reference").cli_reference(parser)
    commands = _parsers(parser, "artiplan")[1:]
    assert {title.split()[1] for title, _ in commands} == set(COMMANDS)
    for title, sub in commands:
        assert f"`{title}`\n" in page, f"no section for {title}"
        for action in sub._actions:
            if action.help == argparse.SUPPRESS or isinstance(action, argparse._HelpAction):
                continue
            for flag in action.option_strings:
                assert f"`{flag}" in page, f"{title} {flag} is not in the CLI reference"


def _constants(node: ast.AST) -> set[int]:
    """The integer constants an expression can evaluate to (``0 if ok else 1`` gives both)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, int):
        return {node.value}
    if isinstance(node, ast.IfExp):
        return _constants(node.body) | _constants(node.orelse)
    return set()


def _returned_codes() -> set[int]:
    """Every exit code ``artiplan`` returns: the error classes', the constants the command
    modules return, and ``solve``'s status table."""
    from artiplan.cli.solve import EXIT_CODES

    codes = set(EXIT_CODES.values())
    errors = ast.parse((ROOT / "src" / "artiplan" / "errors.py").read_text(encoding="utf-8"))
    for node in ast.walk(errors):
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "exit_code" for t in node.targets):
            codes |= _constants(node.value)
    for path in sorted((ROOT / "src" / "artiplan" / "cli").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Return) and node.value is not None:
                codes |= _constants(node.value)
    return codes


def test_every_exit_code_is_on_the_exit_code_page() -> None:
    page = (ROOT / "docs" / "reference" / "exit-codes.md").read_text(encoding="utf-8")
    documented = {int(n) for row in re.findall(r"^\| ([\d /]+) \|", page, flags=re.M)
                  for n in row.split("/")}
    documented |= {int(n) for n in re.findall(r"\bwith (\d+)\b", page)}
    returned = _returned_codes()
    assert {0, 1, 2, 3, 4, 6, 70, 130, 143} <= returned  # the reader found the codes
    assert returned <= documented, f"undocumented exit codes: {sorted(returned - documented)}"
