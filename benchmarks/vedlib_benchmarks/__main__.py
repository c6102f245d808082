"""``python -m vedlib_benchmarks``: the benchmark (`vedlib_benchmarks.benchmark.main`)."""
from .benchmark import main

raise SystemExit(main())
