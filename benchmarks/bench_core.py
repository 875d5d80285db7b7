"""Core speed and memory benchmark: python benchmarks/bench_core.py [--model ...] (see `hbc bench -h`)."""

import sys

from hbc.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
