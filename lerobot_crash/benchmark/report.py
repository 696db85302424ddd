"""Table 1 in the paper's layout (markdown and JSON), the paper's numbers beside ours, and the
trajectory maps of Figure 6."""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from lerobot_crash.benchmark import paper
from lerobot_crash.benchmark.methods import DEPTH_PREDICTION, LEARNED, Method
from lerobot_crash.benchmark.runner import Run
from lerobot_crash.envs.sim import load_world
from lerobot_crash.plotting import save_trajectory_map

# The paper's claims that the table must show, checked on our numbers.
HALLWAY_MIN_TIME_S = 180.0  # "autonomously navigating for more than 3 minutes" in Hallway
FAR_AHEAD_FACTOR = 2.0  # "far ahead" of the best straight line: at least twice its distance


@dataclass(frozen=True)
class Cell:
    """One method in one world: the average over its runs, or why there is none."""

    runs: tuple[Run, ...] = ()
    error: str = ""

    @property
    def distance_m(self) -> float:
        return sum(r.distance_m for r in self.runs) / len(self.runs) if self.runs else math.nan

    @property
    def time_s(self) -> float:
        return sum(r.flight_time_s for r in self.runs) / len(self.runs) if self.runs else math.nan


def _number(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.1f}"


def _pair(ours: float, theirs: tuple[float, float] | None, index: int) -> str:
    return f"{_number(ours)} ({theirs[index]:.1f})" if theirs else _number(ours)


def markdown_table(methods: Sequence[Method], worlds: Sequence[str], cells: dict[tuple[str, str], Cell]) -> str:
    """Table 1's layout: blocks of three worlds, avg distance and time per method; each cell
    "ours (paper)"."""
    blocks = [list(block) for block in paper.LAYOUT if all(w in worlds for w in block)]
    laid_out = {w for block in blocks for w in block}
    rest = [w for w in worlds if w not in laid_out]
    blocks += [rest[i:i + 3] for i in range(0, len(rest), 3)]
    lines = []
    for block in blocks:
        titles = [paper.WORLD_TITLES.get(w, w) for w in block]
        lines.append("| | " + " | ".join(f"{t}: Avg Dist (m) | {t}: Avg Time (s)" for t in titles) + " |")
        lines.append("|---|" + "---:|---:|" * len(block))
        for method in methods:
            row = [method.label]
            for world in block:
                cell = cells.get((method.policy_type, world), Cell(error="not run"))
                reference = paper.TABLE1.get(world, {}).get(method.paper_row)
                if cell.error:
                    row += ["failed", "failed"] if cell.error != "not run" else ["-", "-"]
                else:
                    row += [_pair(cell.distance_m, reference, 0), _pair(cell.time_s, reference, 1)]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    return "\n".join(lines)


def claim_checks(worlds: Sequence[str], cells: dict[tuple[str, str], Cell], best_straight: str) -> list[dict]:
    """What the paper's table shows, tested on ours: learned ahead of depth and far ahead of the best
    straight line in every world, and over 3 minutes in hallway."""
    checks = []
    for world in worlds:
        learned = cells.get((LEARNED.policy_type, world), Cell(error="not run"))
        depth = cells.get((DEPTH_PREDICTION.policy_type, world), Cell(error="not run"))
        straight = cells.get((best_straight, world), Cell(error="not run"))
        if not learned.error and not depth.error:
            checks.append({"claim": f"learned ahead of depth prediction in {world}",
                           "holds": learned.distance_m > depth.distance_m,
                           "numbers": f"{learned.distance_m:.1f} m vs {depth.distance_m:.1f} m"})
        if not learned.error and not straight.error:
            checks.append({"claim": f"learned far ahead (x{FAR_AHEAD_FACTOR:g}) of best straight in {world}",
                           "holds": learned.distance_m >= FAR_AHEAD_FACTOR * straight.distance_m,
                           "numbers": f"{learned.distance_m:.1f} m vs {straight.distance_m:.1f} m"})
    hallway = cells.get((LEARNED.policy_type, "hallway"))
    if hallway is not None and not hallway.error:
        checks.append({"claim": "learned flies over 3 minutes on average in hallway",
                       "holds": hallway.time_s > HALLWAY_MIN_TIME_S, "numbers": f"{hallway.time_s:.1f} s"})
    return checks


def end_summary(cell: Cell) -> str:
    """How the runs ended, e.g. "3 collision (2 wall, 1 glass), 2 battery"."""
    reasons = Counter(r.end_reason for r in cell.runs)
    surfaces = Counter(r.collision_surface for r in cell.runs if r.end_reason == "collision")
    parts = []
    for reason, n in sorted(reasons.items()):
        detail = f" ({', '.join(f'{k} {s}' for s, k in sorted(surfaces.items()))})" if reason == "collision" else ""
        parts.append(f"{n} {reason}{detail}")
    return ", ".join(parts)


def write_report(out: Path, methods: Sequence[Method], worlds: Sequence[str], cells: dict[tuple[str, str], Cell],
                 protocol: dict, headings: dict[str, list[dict]]) -> tuple[Path, Path, list[Path]]:
    """Write table.md, table.json and one Figure-6 map per world; returns their paths."""
    checks = claim_checks(worlds, cells, methods[0].policy_type)
    table = markdown_table(methods, worlds, cells)
    ends = ["| method | world | runs ended |", "|---|---|---|"]
    for method in methods:
        for world in worlds:
            cell = cells.get((method.policy_type, world))
            if cell is not None:
                ends.append(f"| {method.label} | {world} | {cell.error.splitlines()[0] if cell.error else end_summary(cell)} |")
    check_lines = [f"- {'yes' if c['holds'] else 'NO'}: {c['claim']} ({c['numbers']})" for c in checks]
    md = "\n".join([
        "# Average distance and average time before collision (Table 1)", "",
        "Each cell: ours (the paper's, in brackets). " + protocol["description"], "",
        table, "## The paper's claims on these numbers", "", *check_lines, "",
        "## How the runs ended", "", *ends, "",
    ])
    md_path, json_path = out / "table.md", out / "table.json"
    md_path.write_text(md)
    results = {
        method.policy_type: {
            world: ({"error": cell.error} if cell.error else {
                "avg_distance_m": round(cell.distance_m, 2), "avg_time_s": round(cell.time_s, 2),
                "runs": [r.as_dict() for r in cell.runs],
            }) | {"paper": dict(zip(("avg_distance_m", "avg_time_s"),
                                    paper.TABLE1.get(world, {}).get(method.paper_row, (None, None))))}
            for world in worlds if (cell := cells.get((method.policy_type, world))) is not None
        }
        for method in methods
    }
    json_path.write_text(json.dumps({
        "protocol": protocol,
        "methods": {m.policy_type: {"label": m.label, "paper_row": m.paper_row} for m in methods},
        "worlds": list(worlds),
        "results": results,
        "checks": checks,
        "best_straight_headings": headings,
    }, indent=2))
    figures = []
    for world in worlds:
        flights = [(m.label, [{"xy": r.xy, "end_reason": r.end_reason} for r in cell.runs])
                   for m in methods if (cell := cells.get((m.policy_type, world))) is not None and not cell.error]
        figures.append(save_trajectory_map(load_world(protocol["world_sources"][world]), flights,
                                           out / f"figure6_{world}.png"))
    return md_path, json_path, figures
