#!/usr/bin/env python3
"""Campaign throughput you can plan with: runs per second per worker of the default campaign,
for each bundled vehicle, on 1 and 2 workers of a dask LocalCluster (the montecarlo dask backend).

Per vehicle and worker count: a first batch of runs measures the rate (after one untimed run per
worker: imports and the compiled plant's cache), a second batch with other seeds checks the
prediction made from the first batch's rate. The predicted wall time of a 50,000-run campaign on
N cores assumes N workers at the 2-worker efficiency (an assumption beyond N = 2: say what your
cluster measures). Last line JSON.
Usage: python parafoil_bringup/benchmarks/bench_campaign.py [--runs 40] [--guidance scp]
"""
import argparse
import json
import time

from parafoil_bringup.core.campaign import load_campaign
from parafoil_bringup.core.executors import local_cluster, run_dask
from parafoil_bringup.montecarlo import _one, campaign_jobs, failed_run

VEHICLES = ("snowflake", "heavy")
TARGET_RUNS = 50_000


def _wall(cluster_workers, cfg, guidance, seeds_a, seeds_b):
    """(wall of batch a, wall of batch b) on one LocalCluster of `cluster_workers` workers."""
    from dask.distributed import Client
    cluster = local_cluster(cluster_workers)
    client = Client(cluster)
    try:
        warm = campaign_jobs(cfg, guidance, range(10_000, 10_000 + cluster_workers))
        client.gather([client.submit(_one, j, pure=False) for j in warm])
        walls = []
        for seeds in (seeds_a, seeds_b):
            t0 = time.perf_counter()
            results = list(run_dask(_one, campaign_jobs(cfg, guidance, seeds), cluster_workers, failed_run,
                                    scheduler=cluster.scheduler_address))
            walls.append(time.perf_counter() - t0)
            assert len(results) == len(seeds)
        return walls
    finally:
        client.close()
        cluster.close()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="bench_campaign", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40,
                    help="runs per batch (small batches understate the efficiency: the last runs leave a worker idle)")
    ap.add_argument("--guidance", choices=("scp", "em"), default="scp")
    args = ap.parse_args(argv)
    out = {"runs_per_batch": args.runs, "guidance": args.guidance}
    for vehicle in VEHICLES:
        cfg = load_campaign(overrides={"vehicle": vehicle})
        a, b = range(args.runs), range(args.runs, 2 * args.runs)
        res = {}
        for n in (1, 2):
            wa, wb = _wall(n, cfg, args.guidance, a, b)
            res[n] = {"rate_per_worker": args.runs / wa / n, "wall_a_s": wa, "wall_b_s": wb}
        r1 = res[1]["rate_per_worker"]
        eff = res[2]["rate_per_worker"] / r1
        v = {"runs_per_s_per_worker_1": r1, "runs_per_s_per_worker_2": res[2]["rate_per_worker"],
             "efficiency_2_workers": eff}
        for n in (1, 2):   # the check: batch b's wall predicted from batch a's rate at 1 worker
            predicted = args.runs / (n * r1 * (1.0 if n == 1 else eff))
            v[f"batch_b_wall_{n}_measured_s"] = res[n]["wall_b_s"]
            v[f"batch_b_wall_{n}_predicted_s"] = predicted
        for n in (1, 2, 16, 64):
            v[f"predicted_{TARGET_RUNS}_runs_on_{n}_cores_h"] = TARGET_RUNS / (n * r1 * (1.0 if n == 1 else eff)) / 3600
        out[vehicle] = v
        print(f"{vehicle}: {r1:.3f} runs/s on 1 worker, {res[2]['rate_per_worker']:.3f} runs/s per worker on 2 "
              f"(efficiency {100 * eff:.0f} %); batch b measured {res[1]['wall_b_s']:.1f} / {res[2]['wall_b_s']:.1f} s "
              f"vs predicted {v['batch_b_wall_1_predicted_s']:.1f} / {v['batch_b_wall_2_predicted_s']:.1f} s (1 / 2 "
              f"workers); {TARGET_RUNS} runs: {v[f'predicted_{TARGET_RUNS}_runs_on_1_cores_h']:.1f} h on 1 core, "
              f"{v[f'predicted_{TARGET_RUNS}_runs_on_2_cores_h']:.1f} h on 2, "
              f"{v[f'predicted_{TARGET_RUNS}_runs_on_64_cores_h']:.2f} h on 64")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
