"""The paper's evaluation (Table 1, Figure 6) as one command: `lerobot-crash benchmark`.

Every method flies every world from its five start poses through `lerobot-eval --env.type=crash_indoor`;
the table is read back from lerobot-eval's `eval_info.json` (distance) and the env's flight records
(time, path, why each run ended).
"""
