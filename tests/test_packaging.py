"""The wheel holds every shipped scenario, and a non-editable install trains and evaluates from an empty folder."""

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from sumo_env.scenarios import known_scenarios, networks_dir

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "--no-build-isolation", "-q", "-w", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    (path,) = out.glob("sumo_env-*.whl")
    return path


@pytest.mark.slow
def test_the_wheel_ships_every_scenario(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = [p for name in known_scenarios() for p in (networks_dir() / name).iterdir() if p.is_file()]
    assert len(shipped) >= 20
    for path in shipped:
        assert f"sumo_env/networks/{path.parent.name}/{path.name}" in names, path
    for module in ("agents/hyperparams/ppo.yml", "agents/hyperparams/env.yml", "sumo_env/py.typed"):
        assert module in names


@pytest.mark.slow
def test_an_installed_wheel_trains_and_evaluates_from_an_empty_folder(wheel, tmp_path):
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)  # what a non-editable install puts on sys.path
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    code = (
        "import sumo_env, agents, sys; assert sumo_env.__file__.startswith(sys.argv[1]), sumo_env.__file__;"
        "from agents import train, evaluate;"
        "assert train.main(['--scenario', 'roundabout', '--total-timesteps', '512', '--no-progress']) == 0;"
        "assert evaluate.main(['runs/roundabout-sumo-ppo-s0', '--episodes', '1', '--no-progress']) == 0"
    )
    proc = subprocess.run([sys.executable, "-c", code, str(site)], cwd=work, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert (work / "runs" / "roundabout-sumo-ppo-s0" / "eval" / "roundabout-sumo" / "eval.json").is_file()
