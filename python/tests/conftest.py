"""Shared fixtures: the command line's JSON, to compare the package with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CLI = Path(os.environ.get("STABLEGRASP_CLI", REPO / "target" / "release" / "stablegrasp"))


def _ensure_cli() -> Path:
    if not CLI.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--bin", "stablegrasp"], cwd=REPO, check=True
        )
    return CLI


@pytest.fixture(scope="session")
def cli():
    """Run the built ``stablegrasp`` binary: ``cli(args...)`` -> (exit code, stdout, stderr)."""
    binary = _ensure_cli()

    def run(*args):
        p = subprocess.run([str(binary), *args], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Run the binary and parse its JSON output (exit code 0 required)."""

    def run(*args):
        code, out, err = cli(*args, "--json")
        assert code == 0, err
        return json.loads(out)

    return run
