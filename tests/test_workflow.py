"""The CI workflow runs the documented commands: the README's Set-up test command on the lowest
and the newest supported Python, and the regeneration check of docs/outputs.md's "Comparing
outputs"."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / ".github" / "workflows" / "ci.yml"


def _readme_commands(doc: str = "README.md") -> list[str]:
    """Every command line of the bash blocks of ``doc`` (comments stripped)."""
    text = (ROOT / doc).read_text()
    blocks = re.findall(r"```bash\n(.*?)```", text, flags=re.S)
    return [line.split("  #")[0].strip() for block in blocks for line in block.splitlines()
            if line.strip()]


def _jobs() -> dict:
    yaml = pytest.importorskip("yaml")  # PyYAML comes with the test extra (dask)
    return yaml.safe_load(WORKFLOW.read_text())["jobs"]


def _runs(job: dict) -> list[str]:
    return [step["run"].strip() for step in job["steps"] if "run" in step]


def test_the_workflow_runs_the_readmes_test_command_on_the_lowest_and_newest_python():
    readme = _readme_commands()
    test_command = next(c for c in readme if "pytest" in c)
    assert _runs(_jobs()["test"]) == [test_command]
    pyproject = (ROOT / "pyproject.toml").read_text()
    lowest = re.search(r'requires-python = ">=(3\.\d+)"', pyproject).group(1)
    assert _jobs()["test"]["strategy"]["matrix"]["python"] == [lowest, "3.x"]


def test_the_scheduled_job_regenerates_and_compares_as_the_docs_say():
    readme = _readme_commands("docs/outputs.md")
    lines = [line.strip() for run in _runs(_jobs()["regenerate"]) for line in run.splitlines()]
    replicate = [line for line in lines if line.startswith("replicate ")]
    # compare's --out only puts its overlays beside the regenerated files
    replicate = [c.removesuffix(" --out regenerated") if c.startswith("replicate compare") else c
                 for c in replicate]
    documented = [c for c in readme if c.startswith("replicate ") and "regenerated" in c]
    assert replicate == documented
    assert replicate[-2:] == ["replicate all --out regenerated",
                              "replicate compare data/ regenerated/data/"]
    assert "python -m pip install -e ." in lines
