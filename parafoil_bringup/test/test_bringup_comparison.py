"""core/comparison.py and `montecarlo --compare`: paired differences against closed forms."""
import json
import math

import numpy as np
from parafoil_bringup.core.comparison import paired_difference, paired_runs
from parafoil_bringup.montecarlo import main


def runs(values, guidance="scp"):
    return [{"seed": s, "guidance": guidance, "miss_m": float(v), "heading_error_deg": 1.0} for s, v in values]


def test_a_constant_shift_is_measured_exactly():
    a = runs(enumerate(np.linspace(1.0, 20.0, 50)))
    b = runs((s, v + 0.5) for s, v in enumerate(np.linspace(1.0, 20.0, 50)))
    c = paired_difference(a, b)
    assert c["pairs"] == 50 and c["dropped"] == 0
    assert math.isclose(c["mean_difference"], 0.5) and math.isclose(c["median_difference"], 0.5)
    assert np.allclose(c["mean_difference_interval"], [0.5, 0.5]) and c["b_worse"] == 50 and c["b_better"] == 0


def test_the_mean_interval_is_the_normal_one_for_many_seeds():
    # 400 paired seeds: the bootstrap 90 % interval of the mean is +-1.645 s / sqrt(n) about it
    rng = np.random.default_rng(3)
    va = rng.gamma(2.0, 2.5, 400)
    d = rng.normal(-0.3, 0.8, 400)
    c = paired_difference(runs(enumerate(va)), runs(enumerate(va + d)))
    half = 1.645 * d.std(ddof=1) / math.sqrt(d.size)
    lo, hi = c["mean_difference_interval"]
    assert math.isclose(c["mean_difference"], d.mean())
    assert lo < d.mean() < hi
    assert math.isclose((hi - lo) / 2, half, rel_tol=0.15)


def test_only_seeds_both_flew_with_a_finite_miss_pair():
    a = runs([(0, 1.0), (1, 2.0), (2, float("nan")), (3, 4.0)])
    b = runs([(0, 1.5), (1, 2.5), (2, 3.0), (5, 9.0)]) + runs([(3, 7.0)], guidance="em")
    seeds, va, vb, dropped = paired_runs(a, b)
    assert seeds == [0, 1] and list(va) == [1.0, 2.0] and list(vb) == [1.5, 2.5]
    assert dropped == 3   # seed 2 (crashed in A), 3 (no SCP run in B), 5 (not in A)
    # a seed flown twice (a resumed campaign) counts with its last run
    assert paired_runs(a + runs([(0, 10.0)]), b)[1][0] == 10.0
    assert paired_difference(runs([(0, 1.0)]), runs([(1, 1.0)])) is None


def test_compare_command(tmp_path, capsys):
    for name, shift in (("a", 0.0), ("b", -0.25)):
        (tmp_path / name).mkdir()
        with open(tmp_path / name / "runs.jsonl", "w") as f:
            for r in runs((s, 3.0 + 0.1 * s + shift) for s in range(20)):
                f.write(json.dumps(r) + "\n")
    assert main(["--compare", str(tmp_path / "a"), str(tmp_path / "b")]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert math.isclose(out["scp_miss_m"]["mean_difference"], -0.25) and out["scp_miss_m"]["pairs"] == 20
    assert out["scp_heading_error_deg"]["mean_difference"] == 0.0
    assert main(["--compare", str(tmp_path / "a"), str(tmp_path / "missing")]) == 2
    assert "does not exist" in capsys.readouterr().err
