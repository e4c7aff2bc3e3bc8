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
    "module", ["agents.compare", "agents.evaluate", "agents.train", "agents.sweep", "sumo_env.check",
               "tools.ship_model", "tools.learning_curves"],
)  # fmt: skip
def test_every_command_ends_through_run_cli(module):
    import importlib
    import inspect

    source = inspect.getsource(importlib.import_module(module).main)
    assert "run_cli(" in source
