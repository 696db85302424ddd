"""`lerobot-train --policy.type=crash_classifier` for real: LeRobot's own CLI, on a crash dataset on disk."""

import re
import subprocess
import sys
from pathlib import Path

BIN = Path(sys.executable).parent


def run(command: list[str], timeout: float = 240) -> str:
    done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-4000:]
    return output


def test_lerobot_train_help_lists_crash_classifier():
    help_text = run([str(BIN / "lerobot-train"), "--help"])
    choices = re.search(r"--policy\.type \{([^}]*)\}", help_text)
    assert choices and "crash_classifier" in choices.group(1).split(",")


def test_lerobot_train_learns_and_the_held_out_episodes_are_scored(tmp_path, crash_dataset):
    output_dir = tmp_path / "train"
    log = run(
        [
            str(BIN / "lerobot-train"),
            "--policy.type=crash_classifier",
            f"--dataset.repo_id={crash_dataset.repo_id}",
            f"--dataset.root={crash_dataset.root}",
            "--dataset.eval_split=0.3",  # LeRobot holds out the last 2 of the 6 episodes
            "--policy.device=cpu",
            "--policy.push_to_hub=false",
            "--policy.backbone=resnet18",
            "--policy.pretrained_backbone_weights=null",
            "--policy.input_size=[32,32]",
            "--policy.optimizer_lr=1e-3",
            "--batch_size=8",
            "--steps=30",
            "--log_freq=10",
            "--eval_steps=30",
            "--save_freq=30",
            "--num_workers=0",
            f"--output_dir={output_dir}",
        ]
    )
    assert "Train/eval split: 4 train, 2 eval" in log
    windows = re.findall(r"step:(\d+) .*? loss:([\d.]+) .*?accuracy_positive:([\d.]+) accuracy_negative:([\d.]+)", log)
    assert [int(step) for step, *_ in windows] == [10, 20, 30]
    assert float(windows[-1][1]) < float(windows[0][1])
    assert re.search(r"step 30: eval_loss=[\d.]+", log)

    checkpoint = output_dir / "checkpoints" / "last" / "pretrained_model"
    assert (checkpoint / "model.safetensors").is_file() and (checkpoint / "train_config.json").is_file()
    report = run(
        [sys.executable, "-m", "lerobot_crash.policies.crash_classifier.evaluation", f"--policy.path={checkpoint}"]
    )
    assert "held-out episodes: [4, 5]" in report
    assert "labelled frames: 8 positive, 8 negative" in report
    accuracy = re.search(r"accuracy: positive ([\d.]+), negative ([\d.]+), balanced ([\d.]+)", report)
    assert accuracy and all(0.0 <= float(value) <= 1.0 for value in accuracy.groups())
