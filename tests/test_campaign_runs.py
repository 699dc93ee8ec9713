"""Campaign results survive a crash and do not depend on the backend.

Short flights (release at 60-80 m) keep the runs cheap: these tests are about the bookkeeping,
not the accuracy. The per-run figures compared are every field but the two timings (the run's wall
time and its median SCP solve time), which no two executions share."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMINGS = ("wall_time_s", "solve_time_ms_median", "median_solve_time_ms", "campaign_wall_time_s")
SHORT = {"release_altitude_m": [60.0, 80.0], "release_distance_m": [50.0, 100.0]}


def _campaign(tmp_path):
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    return str(path)


def _montecarlo(*args, **kw):
    return subprocess.run([sys.executable, "-m", "parafoil_bringup.montecarlo", "--no-progress", *args],
                          capture_output=True, text=True, timeout=600, **kw)


def _runs(out):
    summary = json.load(open(os.path.join(out, "summary.json")))
    return {(r["guidance"], r["seed"]): {k: v for k, v in r.items() if k not in TIMINGS}
            for r in summary["runs"]}, summary["stats"]


def _strip(stats):
    return {k: (_strip(v) if isinstance(v, dict) else v) for k, v in stats.items() if k not in TIMINGS}


def _same_stats(a, b):
    return _strip(a) == _strip(b)


def test_killed_campaign_resumes_to_the_uninterrupted_result(tmp_path):
    camp = _campaign(tmp_path)
    args = ("--runs", "10", "--jobs", "2", "--guidance", "both", "--campaign", camp)
    full = tmp_path / "full"
    assert _montecarlo(*args, "--out", str(full)).returncode == 0
    cut = tmp_path / "cut"
    p = subprocess.Popen([sys.executable, "-m", "parafoil_bringup.montecarlo", "--no-progress", *args, "--out",
                          str(cut)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    runs = cut / "runs.jsonl"
    t0 = time.monotonic()
    while time.monotonic() - t0 < 300 and (not runs.exists() or runs.read_text().count("\n") < 4):
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGKILL)          # the command and its workers, mid-campaign
    p.wait()
    with open(runs, "a") as f:
        f.write('{"seed": 3, "guid')          # a line cut short by the kill
    first = runs.read_text().count("\n")
    assert 4 <= first < 20
    r = _montecarlo(*args, "--out", str(cut), "--resume")
    assert r.returncode == 0, r.stderr
    assert "truncated last line ignored" in r.stderr and f"{first} runs already done" in r.stderr
    lines = [json.loads(x) for x in runs.read_text().splitlines()]
    assert sorted((x["guidance"], x["seed"]) for x in lines) == sorted((g, s) for g in ("em", "scp")
                                                                        for s in range(10))
    a, sa = _runs(full)
    b, sb = _runs(cut)
    assert a == b and _same_stats(sa, sb)
    # the summary, statistics and plots come from runs.jsonl alone
    os.remove(cut / "summary.json")
    r = _montecarlo("--summarize", str(cut))
    assert r.returncode == 0 and _runs(cut)[0] == a
    for png in ("dispersion_cdf.png", "convergence.png", "solver.png"):   # the paper's campaign figures too
        assert (cut / png).stat().st_size > 10000, png


def test_a_worker_that_dies_is_a_failed_run_not_a_hung_campaign(tmp_path, monkeypatch, capsys):
    from parafoil_bringup import montecarlo
    real = montecarlo.run

    def dies_on_seed_2(scn):
        if scn.seed == 2:
            os._exit(9)                       # the worker process vanishes (as with SIGKILL or a segfault)
        return real(scn)
    monkeypatch.setattr(montecarlo, "run", dies_on_seed_2)
    out = tmp_path / "out"
    rc = montecarlo.main(["--runs", "5", "--jobs", "2", "--guidance", "em", "--campaign", _campaign(tmp_path),
                          "--out", str(out), "--no-progress"])
    assert rc == 0
    runs = {r["seed"]: r for r in json.load(open(out / "summary.json"))["runs"]}
    assert sorted(runs) == [0, 1, 2, 3, 4]
    assert runs[2]["flags"][0].startswith("worker process died")
    assert all(not runs[s]["flags"] for s in (0, 1, 3, 4))


@pytest.mark.slow
def test_dask_backend_gives_the_local_results(tmp_path):
    pytest.importorskip("dask.distributed")
    camp = _campaign(tmp_path)
    args = ("--runs", "4", "--jobs", "2", "--guidance", "both", "--campaign", camp)
    assert _montecarlo(*args, "--out", str(tmp_path / "local")).returncode == 0
    r = _montecarlo(*args, "--backend", "dask", "--out", str(tmp_path / "dask"))
    assert r.returncode == 0, r.stderr
    a, sa = _runs(tmp_path / "local")
    b, sb = _runs(tmp_path / "dask")
    assert a == b and _same_stats(sa, sb)
    one = _montecarlo(*args[:2], "--jobs", "1", *args[4:], "--out", str(tmp_path / "one"))   # any worker count
    assert one.returncode == 0 and _runs(tmp_path / "one")[0] == a
