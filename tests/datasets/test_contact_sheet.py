"""Contact sheets: a picture per world of positive frames above negative ones."""

import matplotlib.image
import pytest

from lerobot_crash.datasets.contact_sheet import contact_sheet, main


def test_one_picture_per_world_with_a_column_per_trajectory(collected, tmp_path, capsys):
    root, _ = collected
    assert main(["--root", str(root), "--out", str(tmp_path), "--columns", "2"]) == 0
    pictures = sorted(p.name for p in tmp_path.glob("*.png"))
    assert pictures == ["dataset_contact_sheet_test_hall.png", "dataset_contact_sheet_test_room.png"]
    assert capsys.readouterr().out.count(".png") == 2
    image = matplotlib.image.imread(tmp_path / pictures[0])
    assert image.shape[1] > image.shape[0] and image.std() > 0.05  # two rows of frames, side by side


def test_a_world_the_dataset_does_not_have_is_named(collected, tmp_path):
    with pytest.raises(ValueError, match="no trajectory of world 'atlantis'.*test_room"):
        contact_sheet(collected[0], "atlantis", tmp_path)
