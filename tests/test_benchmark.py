"""The benchmark's verdicts (not its timings): a missed ratio target or a disagreement is a MISS,
which ``--strict`` turns into exit status 1; every target is a ratio; the work count of a
retrofitted step follows the run it counts."""
import ast
import dataclasses
import inspect

import pytest

from vedlib import beams, dynamics, retrofit, trains
from vedlib_benchmarks import benchmark


def test_a_missed_target_or_a_disagreement_is_a_miss(capsys):
    rpt = benchmark._Report()
    rpt.case("fast enough", 0.01, 0.05, "base", ratio_min=3, agree=True)
    rpt.case("too slow", 0.03, 0.05, "base", ratio_min=3)
    rpt.case("wrong", 0.001, 1.0, "base", ratio_min=3, agree=False)
    rpt.case("cold but within", 2.0, 0.8, "warm", slower_max=4.0)
    rpt.case("cold and over", 2.0, 0.4, "warm", slower_max=4.0)
    rpt.case("no target", 0.5)
    out = capsys.readouterr().out
    assert rpt.missed == ["too slow", "wrong", "cold and over"]
    assert out.count("PASS") == 2 and out.count("MISS") == 3 and "DISAGREES" in out
    assert "ratio     5.0x" in out and "ratio     1.7x" in out
    assert " 2.50x its time" in out and " 5.00x its time" in out     # slower_max: fast / base
    with pytest.raises(ValueError, match="a ratio target needs a baseline time"):
        rpt.case("no baseline", 0.5, ratio_min=2)


def test_every_target_of_the_benchmark_is_a_ratio():
    """No case of `main` is judged on an absolute time: the keyword arguments of its cases are
    ratio targets, agreement and the median only."""
    tree = ast.parse(inspect.getsource(benchmark.main))
    keywords = {k.arg for node in ast.walk(tree) if isinstance(node, ast.Call)
                and getattr(node.func, "attr", "") == "case" for k in node.keywords}
    assert keywords <= {"ratio_min", "slower_max", "agree", "median"}, keywords
    assert {"ratio_min", "slower_max"} <= keywords


def test_work_per_step_follows_the_run_it_counts():
    """The count is of the passage it runs: its steps are that passage's, the history's share is
    proportional to the number of dampers, and with two dampers the corrector's grows too."""
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    v = 220 / 3.6
    work, steps = benchmark.work_per_step(deck, trains.hslm_a(2), v, rf)
    p = dynamics.passage(deck, trains.hslm_a(2), v, retrofit=rf)
    assert steps == p.time.size - 1 and all(w > 0 for w in work.values())
    d = rf.dampers[0]
    two = dataclasses.replace(rf, dampers=(dataclasses.replace(d, position=3.0),
                                           dataclasses.replace(d, position=6.7)))
    work2, steps2 = benchmark.work_per_step(deck, trains.hslm_a(2), v, two)
    history = next(k for k in work if k.startswith("history"))
    assert steps2 == steps and work2[history] == 2 * work[history]
    corrector = lambda w: next(x for k, x in w.items() if k.startswith("corrector"))
    assert corrector(work2) > corrector(work)


def test_a_thread_case_is_judged_against_the_machine_in_the_same_round():
    """A round's efficiency is the code's 2-thread ratio over the machine's own in that round: a
    round where the machine gave only 1.2x counts the code's 1.2x as full use of it, and a pool
    that runs its threads one after the other scores 1/2 on a machine that gives 2x."""
    eff = benchmark._efficiencies([0.5, 0.8, 1.0], [1.0, 0.96, 1.0], [0.5, 0.8, 0.5],
                                  [1.0, 0.96, 1.0])
    assert eff == [1.0, 1.0, 0.5]
    assert min(benchmark.THREAD_EFFICIENCY.values()) > 0.5      # the serial pool misses


def test_the_machine_loop_shares_its_work_on_two_threads():
    """The machine's loop does the same work on 1 and 2 threads (two equal pieces)."""
    assert benchmark._ideal(1000, 1) == benchmark._ideal(1000, 2)
    assert benchmark._ideal_size(0.01) >= 1
