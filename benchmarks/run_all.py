"""Run every benchmark of this folder (bench_*.py) and print its figures.

    python benchmarks/run_all.py            # all
    python benchmarks/run_all.py stages     # those whose name contains 'stages'
    python benchmarks/run_all.py workflow   # the whole default study end to end (one command:
                                            # benchmarks/bench_workflow.py; about 8 min on 2 cores)
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    pattern = argv[0] if argv else ""
    status = 0
    for script in sorted(HERE.glob("bench_*.py")):
        if pattern not in script.stem:
            continue
        print(f"=== {script.name}", flush=True)
        status |= subprocess.call([sys.executable, str(script)])
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
