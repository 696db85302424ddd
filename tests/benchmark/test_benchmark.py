"""lerobot-crash benchmark: Table 1 and Figure 6 through lerobot-eval."""

from __future__ import annotations

import json

import pytest

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.policies.factory import make_pre_post_processors

from lerobot_crash.benchmark import paper
from lerobot_crash.benchmark.cli import main
from lerobot_crash.benchmark.methods import BEST_STRAIGHT, DEPTH_PREDICTION, LEARNED, MAP_ORACLE, METHODS
from lerobot_crash.benchmark.report import Cell, claim_checks, markdown_table
from lerobot_crash.benchmark.runner import Run
from lerobot_crash.envs.sim import TEST_WORLDS
from lerobot_crash.envs.sim.floorplan import FloorPlan, StartPose, Wall, dumps
from lerobot_crash.policies.crash_classifier import CrashClassifierConfig, CrashClassifierPolicy
from lerobot_crash.policies.depth_prediction import DepthPredictionConfig, DepthPredictionPolicy
from lerobot_crash.policies.depth_prediction.configuration_depth_prediction import DEPTH_KEY

CAMERA = "observation.images.front"
ACTION = {"action": PolicyFeature(FeatureType.ACTION, (4,))}


def runs(distance: float, time_s: float, n: int = 5) -> tuple[Run, ...]:
    return tuple(Run(seed=1000 + i, start_pose=i, distance_m=distance, flight_time_s=time_s, end_reason="collision",
                     collision_surface="wall", xy=[[0.0, 0.0]]) for i in range(n))


def save(policy, path):
    policy.save_pretrained(path)
    for pipeline in make_pre_post_processors(policy.config):
        pipeline.save_pretrained(path)
    return path


def test_the_table_has_the_papers_layout_and_numbers():
    cells = {(m.policy_type, w): Cell(runs(10.0 + k, 20.0 + k)) for k, m in enumerate(METHODS) for w in TEST_WORLDS}
    table = markdown_table(METHODS, TEST_WORLDS, cells)
    blocks = [block for block in table.split("\n\n") if block.strip()]
    assert len(blocks) == 2
    assert blocks[0].splitlines()[0].startswith("| | Glass door: Avg Dist (m) | Glass door: Avg Time (s) | NSH 4th Floor")
    assert "Hallway With Chairs" in blocks[1].splitlines()[0] and "Wean Hall" in blocks[1].splitlines()[0]
    learned_row = next(line for line in blocks[0].splitlines() if line.startswith(f"| {LEARNED.label}"))
    assert "| 12.0 (27.9) | 22.0 (56.6) | 12.0 (54.0) | 22.0 (120.4) | 12.0 (42.3) | 22.0 (78.4) |" in learned_row
    oracle_row = next(line for line in blocks[1].splitlines() if line.startswith(f"| {MAP_ORACLE.label}"))
    assert "13.0 (95.7)" in oracle_row  # the paper's human pilot beside the oracle that stands in for it
    assert paper.TABLE1["hallway"][paper.OUR_METHOD] == (115.2, 210.0)


def test_the_papers_claims_are_checked_on_the_numbers():
    cells = {(BEST_STRAIGHT.policy_type, "hallway"): Cell(runs(6.0, 6.0)),
             (DEPTH_PREDICTION.policy_type, "hallway"): Cell(runs(30.0, 40.0)),
             (LEARNED.policy_type, "hallway"): Cell(runs(25.0, 200.0))}
    checks = {c["claim"]: c["holds"] for c in claim_checks(["hallway"], cells, BEST_STRAIGHT.policy_type)}
    assert checks == {"learned ahead of depth prediction in hallway": False,
                      "learned far ahead (x2) of best straight in hallway": True,
                      "learned flies over 3 minutes on average in hallway": True}


def test_every_cell_of_a_tiny_benchmark_is_filled_through_lerobot_eval(tmp_path):
    plan = FloorPlan(name="tiny", walls=(Wall(((0, -1.5), (10, -1.5), (10, 1.5), (0, 1.5)), closed=True),),
                     start_poses=(StartPose((2.0, 0.0), 0.0), StartPose((8.0, 0.0), 180.0)) + (StartPose((5.0, 0.5), 90.0),) * 3)
    world = tmp_path / "tiny.yaml"
    world.write_text(dumps(plan))
    classifier = CrashClassifierPolicy(CrashClassifierConfig(
        device="cpu", backbone="resnet18", pretrained_backbone_weights=None, input_size=(32, 32),
        input_features={CAMERA: PolicyFeature(FeatureType.VISUAL, (3, 72, 128))}, output_features=dict(ACTION)))
    depth = DepthPredictionPolicy(DepthPredictionConfig(device="cpu", input_features={
        CAMERA: PolicyFeature(FeatureType.VISUAL, (3, 72, 128)), DEPTH_KEY: PolicyFeature(FeatureType.VISUAL, (1, 36, 64))},
        output_features=dict(ACTION)))
    out = tmp_path / "bench"
    code = main(["--policy", str(save(classifier, tmp_path / "learned")), "--depth-policy",
                 str(save(depth, tmp_path / "depth")), "--out", str(out), "--worlds", "--world-file", str(world),
                 "--episodes", "2", "--battery-s", "3", "--jobs", "2"])
    assert code == 0
    report = json.loads((out / "table.json").read_text())
    assert report["worlds"] == ["tiny"]
    for method in METHODS:
        cell = report["results"][method.policy_type]["tiny"]
        assert [r["start_pose"] for r in cell["runs"]] == [0, 1]
        assert all(r["end_reason"] in ("collision", "small_loop", "battery") for r in cell["runs"])
        assert 0.0 <= cell["avg_time_s"] <= 3.0 and cell["avg_distance_m"] >= 0.0
        # lerobot-eval's own numbers: avg_sum_reward is the table's average distance.
        eval_info = json.loads((out / "eval" / method.policy_type / "tiny" / "eval_info.json").read_text())
        assert eval_info["overall"]["avg_sum_reward"] == pytest.approx(cell["avg_distance_m"], abs=0.006)
        # Its log opens with the command line that repeats it.
        first = (out / "eval" / method.policy_type / "tiny" / "lerobot_eval.log").read_text().splitlines()[0]
        assert first.startswith("$ ") and "lerobot-eval" in first and f"--env.task={world}" in first
    # The map oracle flies its whole (3 s) battery; the best straight line heads for the far wall.
    assert [r["end_reason"] for r in report["results"]["map_oracle"]["tiny"]["runs"]] == ["battery"] * 2
    # Its headings: the longest line from the west end runs east (to a far corner), from the east end west.
    headings = report["best_straight_headings"]["tiny"]
    assert abs(headings[0]["heading_deg"]) < 20 and headings[0]["free_distance_m"] > 7.5
    assert abs(headings[1]["heading_deg"]) > 160 and headings[1]["free_distance_m"] > 5.5
    table = (out / "table.md").read_text()
    rows = [line for line in table.splitlines() if line.startswith("| ") and "Avg Dist" not in line and "runs ended" not in line]
    assert len([r for r in rows if any(r.startswith(f"| {m.label} |") for m in METHODS)]) >= 4
    for method in METHODS:
        row = next(r for r in rows if r.startswith(f"| {method.label} | ") and "tiny" not in r)
        assert "-" not in row.split("|")[2] and "failed" not in row
    assert (out / "figure6_tiny.png").stat().st_size > 10_000


def test_bad_inputs_are_reported_clearly(tmp_path, capsys):
    with pytest.raises(SystemExit, match="not a LeRobot checkpoint"):
        main(["--policy", str(tmp_path), "--out", str(tmp_path / "out"), "--worlds", "hallway"])
    with pytest.raises(SystemExit):
        main(["--policy", str(tmp_path), "--out", str(tmp_path / "out"), "--worlds", "atlantis"])
    assert "unknown world 'atlantis'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--policy", str(tmp_path), "--out", str(tmp_path / "out"), "--worlds"])
    assert "no world to fly" in capsys.readouterr().err
