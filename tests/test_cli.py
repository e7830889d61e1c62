import json

import pytest
from click.testing import CliRunner

from replicate.cli import cli
from replicate.registry import specs


@pytest.fixture
def runner():
    return CliRunner()


def test_help_lists_each_command_once_with_its_alias_and_an_uncut_line(runner):
    res = runner.invoke(cli, ["--help"])
    assert res.exit_code == 0
    listed = res.output.split("Commands:\n")[1].splitlines()
    names = [line.split()[0] for line in listed]
    assert names == sorted({s.name for s in specs()} | set(cli.commands))  # and the CLI's own
    for spec in specs():
        (line,) = [ln for ln in listed if ln.split()[0] == spec.name]
        assert line.split(None, 1)[1] == spec.listing  # the whole title, not cut
        assert (f"(alias: {spec.alias})" in line) == bool(spec.alias)
        assert spec.alias not in names or not spec.alias
    assert all(len(line) <= 80 and "..." not in line for line in listed)


def test_an_alias_is_still_the_command(runner):
    alias, name = runner.invoke(cli, ["tension", "--help"]), runner.invoke(cli, ["fig3", "--help"])
    assert alias.exit_code == name.exit_code == 0
    usage, *rest = alias.output.splitlines()
    assert usage.endswith(" tension [OPTIONS]") and rest == name.output.splitlines()[1:]


def test_solve_help_has_units(runner):
    res = runner.invoke(cli, ["solve", "--help"])
    assert res.exit_code == 0
    for unit in ("pN nm", "pN/nm", "1/nm", "nm^2"):
        assert unit in res.output


def test_solve_json(runner, tmp_path):
    res = runner.invoke(cli, ["solve", "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    record = json.loads(res.output)
    for key in ("length_nm", "radius_nm", "energy_pN_nm", "energy_over_kappa", "n_nodes",
                "seconds", "converged", "model"):
        assert key in record
    assert record["converged"] is True and record["model"] == "published"
    assert 100 < record["length_nm"] < 120
    header = (tmp_path / "data" / "solve.csv").read_text().splitlines()[0]
    assert "r_nm" in header and "z_nm" in header and "lambda_pN_per_nm" in header
    assert (tmp_path / "figures" / "solve.png").stat().st_size > 0
    side = json.loads((tmp_path / "data" / "solve.json").read_text())
    assert side["parameters"]["kappa"] == 42 and "replicate_version" in side


@pytest.mark.parametrize("args, name", [
    (["--kappa", "-1"], "kappa"), (["--lambda0", "nan"], "lambda0"),
    (["--coat-area", "2e6"], "coat_area"), (["--model", "magic"], "model"),
    (["--kappa", "abc"], "kappa"),
])
def test_bad_input_is_one_line_exit_2(runner, tmp_path, args, name):
    res = runner.invoke(cli, ["solve", "--out", str(tmp_path), *args])
    assert res.exit_code == 2
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error:") and name in lines[0]
    assert "Traceback" not in res.output


def test_failed_solve_is_one_line_exit_1(runner, tmp_path):
    """An equilibrium that cannot be found in the time allowed: exit status 1, one line naming
    the reason, no outputs written."""
    res = runner.invoke(cli, ["solve", "--lambda0", "0", "--tol", "1e-3", "--out",
                              str(tmp_path)], catch_exceptions=False)
    assert res.exit_code == 1, res.output
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: solve failed")
    assert not list((tmp_path / "data").glob("solve*"))


def test_model_is_a_choice_in_every_command(runner):
    for cmd in ("solve", "fig5", "continue", "cusp", "all"):
        res = runner.invoke(cli, [cmd, "--help"])
        assert "[published|variational]" in res.output, cmd
