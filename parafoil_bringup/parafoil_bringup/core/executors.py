"""Where campaign runs execute: this machine's processes (``local``) or a Dask cluster (``dask``).

Both take the same picklable per-run function and jobs and yield each result as it finishes, so a
campaign's figures do not depend on the backend or the worker count. A run that raises is already
a result (the run function records it); a worker that dies is recorded here as a failed run with
its seed and the error, never a hung campaign.
"""
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context


def run_local(fn, jobs, workers, on_failure):
    """Yield fn(job) for every job on `workers` processes. At most one job per worker is in flight,
    so when a worker dies the suspects are known: each is then run alone once more, and one that
    kills its worker again becomes on_failure(job, reason)."""
    ctx = get_context("fork")
    pending = list(reversed(jobs))
    suspects = []
    while pending or suspects:
        if suspects:
            job = suspects.pop()
            with ProcessPoolExecutor(1, mp_context=ctx) as ex:
                try:
                    yield ex.submit(fn, job).result()
                except BrokenProcessPool as e:
                    yield on_failure(job, f"worker process died: {e}")
            continue
        running = {}
        ex = ProcessPoolExecutor(workers, mp_context=ctx)
        try:
            while pending or running:
                while pending and len(running) < workers:
                    fut = ex.submit(fn, pending[-1])   # raises BrokenProcessPool on a broken pool:
                    running[fut] = pending.pop()       # the job then stays pending
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in done:
                    result = fut.result()          # BrokenProcessPool when a worker died
                    del running[fut]
                    yield result
        except BrokenProcessPool:
            suspects.extend(running.values())
        finally:
            ex.shutdown(wait=False, cancel_futures=True)


def local_cluster(workers):
    """A dask LocalCluster of `workers` single-threaded processes on loopback, no dashboard."""
    from dask.distributed import LocalCluster
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address=None)


def run_dask(fn, jobs, workers, on_failure, scheduler=None):
    """Yield fn(job) for every job on a dask.distributed cluster: a LocalCluster of `workers`
    single-threaded processes on loopback, or the scheduler at `scheduler` (tcp://host:8786). Dask
    retries a task whose worker died and then reports it (KilledWorker): that is on_failure."""
    from dask.distributed import Client, as_completed
    cluster = local_cluster(workers) if scheduler is None else None
    client = Client(cluster if cluster is not None else scheduler)
    try:
        futures = {client.submit(fn, job, pure=False): job for job in jobs}
        for fut in as_completed(futures):
            try:
                yield fut.result()
            except Exception as e:  # KilledWorker, a lost scheduler: the run is recorded, the campaign goes on
                yield on_failure(futures[fut], f"{type(e).__name__}: {e}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


BACKENDS = {"local": run_local, "dask": run_dask}
