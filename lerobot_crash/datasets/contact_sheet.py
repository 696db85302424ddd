"""Contact sheets: for each world of a crash dataset, positive frames (the start of a run: keep
going) above negative frames (the last second before the hit: don't), one column per trajectory.

    python -m lerobot_crash.datasets.contact_sheet --root DIR --out docs [--columns 6]

writes ``dataset_contact_sheet_<world>.png`` per world into ``--out``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lerobot_crash.datasets.features import FRAMES_TO_COLLISION_KEY, IMAGE_KEY, LABEL_KEY, labeling_info  # noqa: E402
from lerobot_crash.datasets.writer import read_episode_columns  # noqa: E402


def _frame(dataset, index: int) -> np.ndarray:
    return (dataset[index][IMAGE_KEY].permute(1, 2, 0).numpy() * 255).round().astype(np.uint8)


def contact_sheet(root: Path, world: str, out: Path, columns: int = 6, repo_id: str = "local/crash_dataset") -> Path:
    """One world's sheet: row 1 the first frame of each trajectory (label 1), row 2 the frame half
    way through its negative part (label 0); each column one trajectory, titled with what it hit."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    episodes = read_episode_columns(root)
    mine = episodes[episodes["crash/world"] == world]
    if mine.empty:
        raise ValueError(f"no trajectory of world {world!r} in {root}; it has {sorted(episodes['crash/world'].unique())}")
    chosen = mine.iloc[np.linspace(0, len(mine) - 1, min(columns, len(mine))).round().astype(int)]
    dataset = LeRobotDataset(repo_id, root=root, episodes=[int(e) for e in chosen["episode_index"]])
    n_negative = labeling_info(dataset.meta.features)["n_negative"]
    frames = dataset.hf_dataset.select_columns(["episode_index", LABEL_KEY, FRAMES_TO_COLLISION_KEY]).to_pandas()
    figure, axes = plt.subplots(2, len(chosen), figsize=(2.2 * len(chosen), 3.0), squeeze=False)
    for column, (_, episode) in enumerate(chosen.iterrows()):
        rows = frames.index[frames["episode_index"] == episode["episode_index"]]
        positive = rows[0]
        negative = rows[frames.loc[rows, FRAMES_TO_COLLISION_KEY] == n_negative // 2][0]
        assert frames.loc[positive, LABEL_KEY] == 1 and frames.loc[negative, LABEL_KEY] == 0
        for row, index, caption in ((0, positive, "positive"), (1, negative, "negative")):
            axis = axes[row][column]
            axis.imshow(_frame(dataset, int(index)), interpolation="nearest")
            axis.set_xticks([])
            axis.set_yticks([])
            if column == 0:
                axis.set_ylabel(caption, fontsize=9)
        distance = episode["crash/distance_m"]
        axes[0][column].set_title(f"{episode['crash/surface']}, {distance:.1f} m run", fontsize=8)
    before_s = (n_negative // 2) / dataset.fps
    figure.suptitle(f"{world}: first frame of each run (label 1) / {before_s:.1f} s before its hit (label 0)",
                    fontsize=9)
    figure.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"dataset_contact_sheet_{world}.png"
    figure.savefig(path, dpi=80)
    plt.close(figure)
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", type=Path, required=True, help="the crash dataset")
    parser.add_argument("--out", type=Path, required=True, help="folder for the PNG files")
    parser.add_argument("--columns", type=int, default=6, help="trajectories per sheet (default 6)")
    parser.add_argument("--worlds", default=None, help="comma-separated worlds (default: every world in the dataset)")
    args = parser.parse_args(argv)
    worlds = args.worlds.split(",") if args.worlds else sorted(read_episode_columns(args.root)["crash/world"].unique())
    for world in worlds:
        print(contact_sheet(args.root, world, args.out, args.columns))
    return 0


if __name__ == "__main__":
    sys.exit(main())
