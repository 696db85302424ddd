"""`lerobot-crash <verb>`: what LeRobot has no verb for. Each verb lives in its own module."""

from __future__ import annotations

import importlib
import sys

# verb -> "module:function"; the function takes argv (the arguments after the verb) and returns an exit code.
COMMANDS: dict[str, str] = {
    "worlds": "lerobot_crash.world_commands:worlds_main",
    "render": "lerobot_crash.world_commands:render_main",
    "virtual-drone": "lerobot_crash.virtual_drone.cli:main",
    "collect": "lerobot_crash.datasets.collect:main",
    "label": "lerobot_crash.datasets.label:main",
    "push": "lerobot_crash.datasets.push:main",
    "record": "lerobot_crash.datasets.record:main",
    "benchmark": "lerobot_crash.benchmark.cli:main",
    "bench": "lerobot_crash.bench:main",
    "demo": "lerobot_crash.demo:main",
}

USAGE = "usage: lerobot-crash <verb> [--help]\n\nverbs:\n" + "\n".join(f"  {v}" for v in COMMANDS)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help"):
        print(USAGE)
        return 0 if argv else 2
    verb, rest = argv[0], argv[1:]
    if verb not in COMMANDS:
        print(f"lerobot-crash: unknown verb {verb!r}\n\n{USAGE}", file=sys.stderr)
        return 2
    module, function = COMMANDS[verb].split(":")
    return int(getattr(importlib.import_module(module), function)(rest) or 0)


if __name__ == "__main__":
    sys.exit(main())
