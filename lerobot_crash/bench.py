"""`lerobot-crash bench [NAME ...] [-- ARGS]`: the speed benchmarks of a source checkout.

Each is a script `benchmarks/bench_<name>.py` that prints numbers (medians on this shared machine), never
pass/fail. With no NAME it runs them all, in name order, as `make bench` does.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

# The benchmarks ship with the repository, beside the package, not inside the installed wheel.
BENCHMARKS_DIR = Path(__file__).resolve().parent.parent / "benchmarks"


def available() -> dict[str, Path]:
    return {path.stem.removeprefix("bench_"): path for path in sorted(BENCHMARKS_DIR.glob("bench_*.py"))}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="lerobot-crash bench",
        description="Run the speed benchmarks (benchmarks/bench_*.py); each prints its numbers.",
        epilog="Arguments after -- go to every benchmark run, e.g. lerobot-crash bench sim -- --repeats 3",
    )
    parser.add_argument("names", nargs="*", help="which benchmarks (default: all); --list shows them")
    parser.add_argument("--list", action="store_true", help="list the benchmarks and what each measures")
    argv = list(sys.argv[1:] if argv is None else argv)
    passed = argv[argv.index("--") + 1:] if "--" in argv else []
    args = parser.parse_args(argv[: argv.index("--")] if "--" in argv else argv)

    benchmarks = available()
    if not benchmarks:
        print(f"lerobot-crash bench: no benchmarks in {BENCHMARKS_DIR}; they come with the source checkout "
              "(git clone the project and pip install -e . from it).", file=sys.stderr)
        return 2
    if args.list:
        for name, path in benchmarks.items():
            summary = " ".join(path.read_text().split('"""')[1].strip().split("\n\n")[0].split())
            print(f"{name:10s} {summary}")
        return 0
    unknown = [name for name in args.names if name not in benchmarks]
    if unknown:
        print(f"lerobot-crash bench: no benchmark {', '.join(unknown)}; there are {', '.join(benchmarks)}.",
              file=sys.stderr)
        return 2
    for name in args.names or list(benchmarks):
        print(f"== {benchmarks[name].relative_to(BENCHMARKS_DIR.parent)}", flush=True)
        status = subprocess.call([sys.executable, str(benchmarks[name]), *passed])
        if status != 0:
            print(f"lerobot-crash bench: {name} failed (exit {status})", file=sys.stderr)
            return status
    return 0
