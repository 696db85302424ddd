"""`lerobot-crash worlds` and `lerobot-crash render`, as a user runs them."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from lerobot_crash.cli import main

CLI = str(Path(sys.executable).parent / "lerobot-crash")


def test_worlds_lists_every_world_with_its_split_and_size(capsys):
    assert main(["worlds", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    splits = {r["name"]: r["split"] for r in rows}
    assert [n for n, s in splits.items() if s == "test"] == [
        "glass_door", "nsh_4th_floor", "nsh_entrance", "wean_hall", "hallway", "hallway_with_chairs"]
    assert sum(s == "train" for s in splits.values()) == 20
    hallway = next(r for r in rows if r["name"] == "hallway")
    assert (hallway["width_m"], hallway["depth_m"]) == (30.0, 2.0)  # the paper's 2 m wide corridor


def test_render_writes_the_camera_view_and_the_map(tmp_path):
    view, plan = tmp_path / "view.png", tmp_path / "map.png"
    done = subprocess.run([CLI, "render", "--world", "hallway", "--pose", "3", "--out", str(view),
                           "--width", "160", "--height", "90"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert np.asarray(Image.open(view)).shape == (90, 160, 3)
    done = subprocess.run([CLI, "render", "--world", "hallway", "--map", "--out", str(plan)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert Image.open(plan).size[0] > 200


def test_render_of_a_broken_world_file_says_what_is_wrong(tmp_path, capsys):
    bad = tmp_path / "mine.yaml"
    bad.write_text("name: mine\nwalls:\n  - points: [[0, 0], [4, 0]]\n    thicknes: 0.2\n"
                   "start_poses: [{at: [1, 1]}, {at: [1, 1]}, {at: [1, 1]}, {at: [1, 1]}, {at: [1, 1]}]\n")
    assert main(["render", "--world", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "`walls[0].thicknes` (line 4)" in err and "did you mean 'thickness'" in err
    assert not (tmp_path / "x.png").exists()


def test_rendering_picks_a_headless_backend_by_itself():
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    code = ("import os; from lerobot_crash.envs.sim import Simulator, load_world; "
            "s = Simulator(load_world('hallway')); s.render(); print(os.environ['MUJOCO_GL'])")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() in ("egl", "osmesa")
