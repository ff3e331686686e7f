import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # generators.py

REPO = Path(__file__).resolve().parents[3]
CLI = Path(os.environ.get("PNPKIT_CLI", REPO / "build" / "cli" / "pnpkit"))


def run_cli(problems, *args):
    """`pnpkit solve` of problem dicts (or raw JSON lines): one parsed result per problem."""
    if not CLI.exists():
        pytest.fail(f"no CLI at {CLI}: set PNPKIT_CLI, or build it (cmake --build build)")
    lines = [p if isinstance(p, str) else json.dumps(p) for p in problems]
    run = subprocess.run([str(CLI), "solve", *args], input="\n".join(lines) + "\n", capture_output=True, text=True,
                         timeout=300)
    assert run.returncode in (0, 1), f"{CLI} exited {run.returncode}: {run.stderr}"
    results = [json.loads(line) for line in run.stdout.splitlines() if line.strip()]
    assert len(results) == len(lines), "one result line per problem line"
    return results


@pytest.fixture(scope="session")
def cli():
    return run_cli
