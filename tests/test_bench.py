"""`lerobot-crash bench`: the speed benchmarks of the checkout, by name."""

from __future__ import annotations

from lerobot_crash.cli import main


def test_list_names_every_benchmark_script_with_what_it_measures(capsys):
    assert main(["bench", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["ardrone", "collect", "eval", "policy", "sim"]
    assert any("Simulator speed on one core" in line for line in lines)


def test_an_unknown_name_is_refused_with_the_names_there_are(capsys):
    assert main(["bench", "simulator"]) == 2
    err = capsys.readouterr().err
    assert "no benchmark simulator" in err and "sim" in err


def test_arguments_after_the_double_dash_reach_the_benchmark_and_its_failure_is_reported(capfd):
    assert main(["bench", "sim", "--", "--no-such-flag"]) == 2
    err = capfd.readouterr().err
    assert "--no-such-flag" in err  # the benchmark's own argparse saw it
    assert "sim failed (exit 2)" in err
