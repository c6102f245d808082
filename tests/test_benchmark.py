"""The benchmark's verdicts (not its timings): a missed target or a disagreement is a MISS, which
``--strict`` turns into exit status 1; the work count of a retrofitted step adds up."""
from vedlib import beams, retrofit, trains
from vedlib_benchmarks import benchmark


def test_a_missed_target_or_a_disagreement_is_a_miss(capsys):
    rpt = benchmark._Report()
    rpt.case("fast enough", 0.01, 0.05, "base", ratio_min=3, time_max=0.02, agree=True)
    rpt.case("too slow", 0.03, 0.05, "base", ratio_min=3)
    rpt.case("wrong", 0.001, 1.0, "base", ratio_min=3, agree=False)
    rpt.case("no target", 0.5)
    out = capsys.readouterr().out
    assert rpt.missed == ["too slow", "wrong"]
    assert out.count("PASS") == 1 and out.count("MISS") == 2 and "DISAGREES" in out
    assert "ratio     5.0x" in out and "ratio     1.7x" in out


def test_work_per_step_counts_the_history_and_the_corrector():
    deck, rf = beams.load("vinival"), retrofit.load("vinival-h107")
    work, steps = benchmark.work_per_step(deck, trains.hslm_a(2), 220 / 3.6, rf)
    assert steps == 8844 and all(w > 0 for w in work.values())
    history = next(w for k, w in work.items() if k.startswith("history"))
    assert history == 2 * 7 + 5 * 81 and history > sum(work.values()) / 2
