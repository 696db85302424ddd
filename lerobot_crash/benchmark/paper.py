"""Table 1 of the paper ("Average distance and average time before collision"), for reference."""

from __future__ import annotations

# The paper's rows, as printed.
BEST_STRAIGHT, DEPTH_PREDICTION, OUR_METHOD, HUMAN = "Best Straight", "Depth Prediction", "Our Method", "Human"

# world -> paper row -> (average distance (m), average time (s)).
TABLE1: dict[str, dict[str, tuple[float, float]]] = {
    "glass_door": {BEST_STRAIGHT: (3.3, 3.0), DEPTH_PREDICTION: (3.1, 5.0), OUR_METHOD: (27.9, 56.6), HUMAN: (84.0, 145.0)},
    "nsh_4th_floor": {BEST_STRAIGHT: (6.2, 7.0), DEPTH_PREDICTION: (14.0, 28.3), OUR_METHOD: (54.0, 120.4),
                      HUMAN: (99.9, 209.0)},
    "nsh_entrance": {BEST_STRAIGHT: (2.7, 3.0), DEPTH_PREDICTION: (13.4, 22.6), OUR_METHOD: (42.3, 78.4),
                     HUMAN: (119.6, 196.0)},
    "hallway": {BEST_STRAIGHT: (6.2, 6.6), DEPTH_PREDICTION: (24.9, 26.6), OUR_METHOD: (115.2, 210.0), HUMAN: (95.7, 141.0)},
    "hallway_with_chairs": {BEST_STRAIGHT: (2.7, 3.1), DEPTH_PREDICTION: (25.5, 43.5), OUR_METHOD: (86.9, 203.5),
                            HUMAN: (69.3, 121.0)},
    "wean_hall": {BEST_STRAIGHT: (4.2, 4.6), DEPTH_PREDICTION: (11.6, 22.1), OUR_METHOD: (22.4, 47.0), HUMAN: (70.6, 126.0)},
}

# The paper's names of the worlds, and its two blocks of three columns.
WORLD_TITLES = {
    "glass_door": "Glass door", "nsh_4th_floor": "NSH 4th Floor", "nsh_entrance": "NSH Entrance",
    "hallway": "Hallway", "hallway_with_chairs": "Hallway With Chairs", "wean_hall": "Wean Hall",
}
LAYOUT = (("glass_door", "nsh_4th_floor", "nsh_entrance"), ("hallway", "hallway_with_chairs", "wean_hall"))
