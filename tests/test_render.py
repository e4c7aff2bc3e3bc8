"""Rendering: rgb_array frames on both backends, sumo-gui in human mode, videos and plots."""

import json
import os
import shutil
import subprocess
import sys
import textwrap

import gymnasium as gym
import numpy as np
import pytest
from PIL import Image

import sumo_env
from agents import evaluate
from sumo_env.errors import ConfigError
from sumo_env.render import EGO


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_rgb_array_frame_size_content_and_ego_position(backend):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", render_mode="rgb_array", render_size=320)
    try:
        obs, _ = env.reset(seed=1)
        for _ in range(5):
            obs, *_ = env.step(np.array([0.3, 0.0], dtype=np.float32))
        frame = env.render()
    finally:
        env.close()
    assert frame.shape == (320, 320, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 4  # not blank: background, road, markings, cars
    if backend == "highway":  # highway-env's own renderer: its default vehicle colour marks our (plain Vehicle) ego
        from highway_env.vehicle.graphics import VehicleGraphics

        ego_colour = VehicleGraphics.DEFAULT_COLOR
    else:
        ego_colour = EGO
    # the view is centred on the ego, which is drawn in the ego colour
    centre = frame[155:165, 155:165].reshape(-1, 3)
    assert np.any(np.all(centre == ego_colour, axis=1))
    pixels = np.argwhere(np.all(frame == ego_colour, axis=2))
    assert np.abs(pixels.mean(axis=0) - 160).max() < 8


def test_render_mode_none_renders_nothing_and_bad_modes_are_refused():
    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    try:
        env.reset(seed=0)
        assert env.unwrapped.render() is None and env.unwrapped.backend._renderer is None
    finally:
        env.close()
    with pytest.raises(ConfigError, match="render_mode 'ascii'"):
        gym.make(sumo_env.ENV_ID, scenario="tiny", render_mode="ascii")
    from fakes import FakeBackend

    from sumo_env.env import DrivingEnv

    with pytest.raises(ConfigError, match="human.*needs a backend given by name"):
        DrivingEnv(backend=FakeBackend(), render_mode="human")


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs Xvfb (.ci/run installs it)")
def test_human_mode_opens_sumo_gui_following_the_ego(tmp_path):
    script = textwrap.dedent(f"""
        import numpy as np, gymnasium as gym, sumo_env
        env = gym.make(sumo_env.ENV_ID, scenario="tiny", render_mode="human")
        env.reset(seed=0)
        for _ in range(4):
            env.step(np.array([0.3, 0.0], dtype=np.float32))
        gui = env.unwrapped.backend._sim.gui
        print("tracked:", gui.getTrackedVehicle("View #0"))
        gui.screenshot("View #0", {str(tmp_path / "gui.png")!r})
        env.step(np.array([0.3, 0.0], dtype=np.float32))
        env.close()
    """)
    proc = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable, "-c", script],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "tracked: ego" in proc.stdout
    assert (tmp_path / "gui.png").stat().st_size > 500


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs Xvfb (.ci/run installs it)")
def test_human_mode_on_highway_opens_highway_envs_window():
    script = textwrap.dedent("""
        import numpy as np, gymnasium as gym, pygame, sumo_env
        env = gym.make(sumo_env.ENV_ID, backend="highway", scenario="roundabout", render_mode="human", render_size=300)
        env.reset(seed=0)
        for _ in range(3):
            env.step(np.array([0.3, 0.0], dtype=np.float32))
        surface = pygame.display.get_surface()
        print("window:", surface.get_size(), pygame.display.get_driver())
        env.close()
    """)
    env = {k: v for k, v in os.environ.items() if k != "SDL_VIDEODRIVER"}  # rgb_array tests here set "offscreen"
    proc = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable, "-c", script],
        capture_output=True,
        text=True,
        timeout=180,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "window: (300, 300) x11" in proc.stdout


def test_evaluate_writes_video_with_one_frame_per_step_and_plots(tmp_path):
    out = tmp_path / "eval"
    code = evaluate.main(
        [
            "--controller",
            "lane-follower",
            "--scenario",
            "tiny",
            "--episodes",
            "2",
            "--video",
            "1",
            "--plots",
            "2",
            "--out",
            str(out),
            "--no-progress",
        ]
    )
    assert code == 0
    result = json.loads((out / "eval.json").read_text())
    steps = result["episode_records"][0]["steps"]
    with Image.open(out / "media" / "episode0.gif") as gif:
        assert gif.n_frames == steps + 1  # the reset frame, then one per step
        assert gif.size == (600, 600)
    assert not (out / "media" / "episode1.gif").exists()
    for k in (0, 1):
        for kind in ("trajectory", "series"):
            path = out / "media" / f"episode{k}-{kind}.png"
            assert path.stat().st_size > 10_000, path
    assert sorted(result["media"]) == sorted(str(p.relative_to(out)) for p in (out / "media").iterdir())


def test_screenshot_script_writes_images(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "tools.screenshots", "--out", str(tmp_path), "--scenario", "tiny"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    for name in ("frame-sumo.png", "frame-highway.png", "trajectory.png"):
        assert (tmp_path / name).stat().st_size > 5_000, name
