"""sumo_env.cli: every command ends the same way: a result, one line of error (status 2), or Ctrl-C (status 130)."""

import pytest

from sumo_env.cli import run_cli
from sumo_env.errors import ConfigError


def test_errors_are_one_line_with_the_programs_name_and_status_2(capsys):
    def body():
        raise ConfigError("first line\nsecond   line")

    assert run_cli("evaluate", body) == 2
    assert capsys.readouterr().err == "evaluate: error: first line second line\n"


def test_ctrl_c_is_status_130_saying_what_was_kept(capsys):
    def body():
        raise KeyboardInterrupt

    assert run_cli("sweep", body, interrupted="the finished trials are kept") == 130
    assert capsys.readouterr().err == "sweep: interrupted: the finished trials are kept\n"
    assert run_cli("train", body) == 130 and capsys.readouterr().err == ""


def test_a_body_returns_its_status_and_other_exceptions_are_not_hidden():
    assert run_cli("x", lambda: None) == 0 and run_cli("x", lambda: 1) == 1

    def bug():
        raise ValueError("a bug, not an input error")

    with pytest.raises(ValueError):
        run_cli("x", bug)


@pytest.mark.parametrize(
    "module",
    [
        "agents.compare",
        "agents.evaluate",
        "agents.train",
        "agents.sweep",
        "sumo_env.check",
        "tools.ship_model",
        "tools.learning_curves",
    ],
)
def test_every_command_ends_through_run_cli(module):
    import importlib
    import inspect

    source = inspect.getsource(importlib.import_module(module).main)
    assert "run_cli(" in source


@pytest.mark.parametrize(
    "module",
    [
        "agents.train",
        "agents.evaluate",
        "agents.compare",
        "agents.sweep",
        "agents.demo",
        "sumo_env.check",
        "tools.ship_model",
        "tools.learning_curves",
        "tools.select_checkpoint",
        "tools.transfer",
        "tools.bench",
        "tools.bench_report",
        "tools.fidelity",
        "tools.parity",
        "tools.soak",
        "tools.train_bench",
        "tools.tune_lane_follower",
        "tools.screenshots",
        "tools.netedit_save",
    ],
)
def test_every_flag_of_every_command_says_what_it_does(module, capsys):
    import importlib

    main = importlib.import_module(module).main
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    assert text.startswith("usage: ") and ".py" not in text.splitlines()[0]  # the command's own name, not a file's
    import re

    lines = text.splitlines()
    bare = [
        line.split()[0]
        for line, after in zip(lines, [*lines[1:], ""], strict=True)
        # an option alone on its line (argparse puts long ones there) with no indented help below it
        if re.fullmatch(r"  (-[-\w]+|\w[\w-]*)(?: [A-Z_:=.\[\] ]+)?(?:, -[-\w]+(?: [A-Z_:=.\[\] ]+)?)?", line)
        and not re.match(r" {6,}\S", after)
    ]
    assert not bare, f"flags without help text: {bare}"
