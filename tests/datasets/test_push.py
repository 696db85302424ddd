"""`lerobot-crash push`: what goes to the Hub (files, card, tags) is shown without a network; a push
that cannot reach the Hub or may not write there fails clearly, prints no token and changes nothing."""

from __future__ import annotations

import http.server
import json
import os
import shutil
import subprocess
import sys
import threading

import pytest
from huggingface_hub import constants

from lerobot_crash.datasets.push import PushConfig, PushError, main, plan, push

TOKEN = "hf_" + "x7Qk" * 8  # a token-shaped secret that must never be printed


@pytest.fixture
def dataset(collected, tmp_path):
    root = tmp_path / "crashes"
    shutil.copytree(collected[0], root)
    (root / "images" / "observation.images.front").mkdir(parents=True)  # LeRobot's image staging: never pushed
    (root / "images" / "observation.images.front" / "frame-000000.png").write_bytes(b"png")
    return root


def test_the_plan_lists_the_dataset_files_and_leaves_out_image_staging(dataset):
    the_plan = plan(dataset, "someone/crashes")
    assert "README.md" in the_plan.files and "meta/info.json" in the_plan.files
    assert any(f.startswith("data/") and f.endswith(".parquet") for f in the_plan.files)
    assert any(f.startswith("videos/observation.images.front/") and f.endswith(".mp4") for f in the_plan.files)
    assert any(f.startswith("meta/episodes/") for f in the_plan.files)
    assert not any(f.startswith("images/") for f in the_plan.files)
    assert not any(f.startswith("videos/") for f in plan(dataset, "someone/crashes", push_videos=False).files)
    assert the_plan.size_bytes == sum((dataset / f).stat().st_size for f in the_plan.files)


def test_the_card_has_the_labels_the_counts_and_what_was_hit(dataset, collected):
    summary = collected[1]
    card = plan(dataset, "someone/crashes").card
    assert card.startswith("---\n") and "license: apache-2.0" in card and "- robotics" in card
    assert "| N+ | 10 frames (1.0 s)" in card and "| N- | 10 frames (1.0 s)" in card
    assert "| collision threshold | 10.0 m/s^2" in card
    assert f"| crashes (episodes, one straight run each) | {summary['crashes']} |" in card
    assert f"| positive frames (label 1) | {summary['positive']} |" in card
    assert "### What was hit" in card
    for surface, n in summary["surfaces"].items():
        assert f"| {surface} | {n} |" in card
    assert "test_room" in card and "test_hall" in card
    assert 'LeRobotDataset("someone/crashes")' in card and "Gandhi" in card


def test_the_tags_say_what_the_dataset_is(dataset):
    tags = plan(dataset, "someone/crashes").tags
    assert tags[0] == "LeRobot" and {"lerobot-crash", "ardrone", "crash", "simulation"} <= set(tags)


def test_the_dry_run_prints_the_plan(dataset, capsys):
    assert main([f"--root={dataset}", "--repo_id=someone/crashes", "--dry_run=true"]) == 0
    out = capsys.readouterr().out
    assert "would push" in out and "someone/crashes" in out and "meta/info.json" in out and "images/" not in out
    assert "### What was hit" in out


@pytest.mark.parametrize("repo_id", ["crashes", "a/b/c", "me/bad name", ""])
def test_a_malformed_repo_id_is_refused_before_any_network(dataset, repo_id):
    with pytest.raises(PushError, match="USER/NAME"):
        push(PushConfig(root=dataset, repo_id=repo_id))


def test_a_directory_that_is_no_dataset_is_refused(tmp_path):
    with pytest.raises(PushError, match="not a LeRobot dataset"):
        push(PushConfig(root=tmp_path, repo_id="someone/crashes"))


def test_an_offline_push_fails_clearly_and_changes_nothing(dataset, tree_digest):
    before = tree_digest(dataset)
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "HF_TOKEN": TOKEN}
    run = subprocess.run([sys.executable, "-m", "lerobot_crash.cli", "push", f"--root={dataset}",
                          "--repo_id=someone/crashes"], env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 1
    assert "offline mode is on (HF_HUB_OFFLINE is set)" in run.stderr and "Nothing was changed" in run.stderr
    assert TOKEN not in run.stdout + run.stderr
    assert tree_digest(dataset) == before


class _RefusingHub(http.server.BaseHTTPRequestHandler):
    """Answers every request as the Hub answers a request without valid credentials."""

    def _refuse(self):
        body = json.dumps({"error": "Invalid credentials in Authorization header"}).encode()
        self.send_response(401)
        self.send_header("Content-Type", "application/json")
        self.send_header("X-Error-Message", "Invalid credentials in Authorization header")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    do_GET = do_POST = do_PUT = do_DELETE = do_HEAD = _refuse

    def log_message(self, *args):
        pass


def test_an_unauthenticated_push_fails_clearly_and_changes_nothing(dataset, tree_digest, monkeypatch, capsys):
    hub = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _RefusingHub)
    threading.Thread(target=hub.serve_forever, daemon=True).start()
    monkeypatch.setattr(constants, "ENDPOINT", f"http://127.0.0.1:{hub.server_address[1]}")
    monkeypatch.setenv("HF_TOKEN", TOKEN)
    before = tree_digest(dataset)
    try:
        assert main([f"--root={dataset}", "--repo_id=someone/crashes"]) == 1
    finally:
        hub.shutdown()
    err = capsys.readouterr().err
    assert "the Hub refused the upload (401)" in err and "hf auth login" in err and "Nothing was changed" in err
    assert TOKEN not in err
    assert tree_digest(dataset) == before
