"""Benchmarks of vedlib, apart from the library: `benchmark` times each fast path of vedlib beside
its baseline (``python -m vedlib_benchmarks``); `baseline` holds the baseline kernels (a
one-speed-at-a-time bare envelope, a plain loop, the elimination predictor-corrector), which the
tests also use as oracles. Installed by requirements.txt (``-e ./benchmarks``), not in the wheel
of vedlib."""
