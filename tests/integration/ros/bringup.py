"""Runs inside the tests' private network namespace: ``artiplan ros up`` with the given
options, the outside client's scenarios against it, then SIGTERM (``"stop": "ctrl-c"``: SIGINT
to its whole process group, as a terminal's Ctrl-C); prints one JSON line (the scenarios'
reports, what ``ros up`` said, and whether any process is left).

``python bringup.py '{"up": [...], "scenarios": [["task", "--kill-perception"], ...]}'``
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil

CLIENT = Path(__file__).with_name("outside_client.py")


def main() -> int:
    spec = json.loads(sys.argv[1])
    ctrl_c = spec.get("stop") == "ctrl-c"
    # Its own process group for Ctrl-C, which a terminal sends to every process of the group:
    # the nodes get SIGINT at the same moment as ``ros up``.
    up = subprocess.Popen([sys.executable, "-m", "artiplan.cli.main", "ros", "up", *spec["up"]],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          start_new_session=ctrl_c)
    lines: list[str] = []
    ready = threading.Event()

    def read() -> None:
        assert up.stdout is not None
        for line in up.stdout:
            lines.append(line.rstrip("\n"))
            if "ros up: ready" in line:
                ready.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    report: dict[str, object] = {"ready": ready.wait(spec.get("ready_seconds", 120))}
    descendants = psutil.Process(up.pid).children(recursive=True)
    pids = [p.pid for p in descendants]
    results = []
    if report["ready"]:
        for scenario in spec["scenarios"]:
            args = [str(a) for a in scenario]
            if "--kill-perception" in args:
                # The node's name follows ``ros node`` (every node's parameters also
                # say ``perception:=…``).
                perception = [p for p in descendants
                              if "node perception " in " ".join(p.cmdline())]
                args.append(str(perception[0].pid))
            started = time.monotonic()
            done = subprocess.run([sys.executable, str(CLIENT), *args], capture_output=True,
                                  text=True, timeout=spec.get("scenario_seconds", 240),
                                  check=False)
            out = [line for line in done.stdout.splitlines() if line.startswith("{")]
            results.append({"scenario": args[0], "seconds": time.monotonic() - started,
                            "report": json.loads(out[-1]) if out else None,
                            "stderr": done.stderr[-3000:]})
    alive_before = [p.pid for p in psutil.Process(up.pid).children(recursive=True)]
    if ctrl_c:
        os.killpg(up.pid, signal.SIGINT)
    else:
        up.send_signal(signal.SIGTERM)
    try:
        code = up.wait(60)
    except subprocess.TimeoutExpired:
        up.kill()
        code = -999
    reader.join(5)
    time.sleep(0.5)
    every = set(pids) | set(alive_before)
    left = [pid for pid in every if psutil.pid_exists(pid)
            and psutil.Process(pid).status() != psutil.STATUS_ZOMBIE]
    # Every line: the checks look for early rejections, which a tail of the log can lose.
    report.update(results=results, up_exit=code, up_output=lines, left=left,
                  children=len(every))
    print(json.dumps(report), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
