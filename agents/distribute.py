"""Run independent tasks in-process, on a local process pool or on Ray; same results.

`run_tasks(fn, tasks, workers, ray_address)` yields (index, result) as tasks finish; `fn`
must be a module-level function (picklable) of one picklable task. A task's exception
propagates with the attribute `task_index` (its index in `tasks`). Ray is imported only
when asked for (`use_ray`); without it installed that is a TetherEnvError telling how to
install it. An instance already initialised in this process (e.g. a test's
`ray.init(num_cpus=2)`) is used as it is.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from tether_env.errors import TetherEnvError


def run_tasks(fn: Callable, tasks: list, workers: int = 1, use_ray: bool = False,
              ray_address: str | None = None) -> Iterator[tuple[int, object]]:
    """(index into `tasks`, fn(task)) for every task, in the order they finish."""
    if use_ray:
        yield from _ray(fn, tasks, ray_address)
    elif workers <= 1 or len(tasks) <= 1:
        for i, task in enumerate(tasks):
            with _index(i):
                result = fn(task)
            yield i, result
    else:
        yield from _pool(fn, tasks, workers)


def _pool(fn, tasks, workers):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")  # no fork of a process with threads
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=context) as pool:
        futures = {pool.submit(fn, task): i for i, task in enumerate(tasks)}
        try:
            for future in as_completed(futures):
                with _index(futures[future]):
                    result = future.result()
                yield futures[future], result
        except BaseException:
            for future in futures:
                future.cancel()
            raise


@contextmanager
def _index(i: int):
    """Tag an exception raised inside with the index of the task it came from."""
    try:
        yield
    except Exception as exc:
        exc.task_index = i
        raise


def require_ray():
    try:
        import ray
    except ImportError:
        raise TetherEnvError("--ray needs Ray: pip install tether_env[ray]") from None
    return ray


def _ray(fn, tasks, address):
    ray = require_ray()
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(fn)
    pending = {remote.remote(task): i for i, task in enumerate(tasks)}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                i = pending.pop(ref)
                with _index(i):
                    result = ray.get(ref)
                yield i, result
    except BaseException:
        for ref in pending:
            ray.cancel(ref)
        raise
