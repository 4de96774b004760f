"""Sweeps on a Dask distributed cluster: :func:`scheduler_executor` connects to a scheduler and
yields an :class:`concurrent.futures.Executor` for :func:`hybrid_rrt.bench.sweep.sweep`.

The only module that imports ``distributed`` (an optional dependency: ``pip install
'hybrid_rrt[cluster]'``), and only when called, so the package works without it.

The client process keeps the sweep's bookkeeping: it decides what is left to run from
``runs.jsonl``, submits those runs and appends each result as it arrives, so a sweep on a cluster
resumes exactly as a local one. The workers only run :func:`~hybrid_rrt.bench.sweep.run_batch`
and need the same ``hybrid_rrt`` installed. Their Verilator builds go to their own
:func:`~hybrid_rrt.sim.env.build_root` (``$HYBRID_RRT_BUILD_DIR``): point it at a shared
directory and every design is built once for the cluster (the cache's file lock serialises
concurrent builds of one design; the filesystem must support ``flock``, as NFSv4 does), or leave
it local and each machine builds each design once. Run one thread per worker process
(``dask worker ADDRESS --nthreads 1 --nworkers K``): a build sets ``MAKEFLAGS`` in the process
environment, so two runs must not share a process.
"""

import logging
from contextlib import contextmanager

__all__ = ["ClusterError", "CONNECT_TIMEOUT", "INSTALL_HINT", "scheduler_executor"]

#: Seconds to wait for the scheduler to answer, and then for its first worker.
CONNECT_TIMEOUT = 10

INSTALL_HINT = "pip install 'hybrid_rrt[cluster]'"


class ClusterError(RuntimeError):
    """The cluster cannot be used: ``distributed`` missing, scheduler unreachable, no workers,
    or a worker without ``hybrid_rrt``. Raised before any run is submitted."""


def _worker_version():
    import hybrid_rrt

    return hybrid_rrt.__version__


@contextmanager
def _quiet(name="distributed"):
    """Dask logs each failed connection attempt; the caller reports the failure once."""
    logger = logging.getLogger(name)
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        logger.setLevel(level)


@contextmanager
def scheduler_executor(address, *, timeout=None, warn=None):
    """Connect to the Dask scheduler at ``address`` (``tcp://host:8786``) and yield an Executor
    whose runs go to its workers; the client closes on exit (unfinished runs are cancelled).

    Fails with :class:`ClusterError` within about ``2 * timeout`` seconds (default
    :data:`CONNECT_TIMEOUT`) when ``distributed``
    is missing, the scheduler does not answer, no worker joins, or a worker cannot import
    ``hybrid_rrt`` (or has another version). ``warn(message)``, if given, is told about workers
    with more than one thread.
    """
    try:
        from distributed import Client
    except ImportError as exc:
        raise ClusterError(
            f"--scheduler needs the 'distributed' package ({INSTALL_HINT}): {exc}"
        ) from None
    import hybrid_rrt

    if timeout is None:
        timeout = CONNECT_TIMEOUT
    try:
        with _quiet():
            client = Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # OSError, TimeoutError, ValueError for a malformed address
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ClusterError(
            f"cannot connect to the Dask scheduler at {address!r}: {reason}"
        ) from None
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except TimeoutError:
            raise ClusterError(
                f"the Dask scheduler at {address!r} has no workers (none joined within "
                f"{timeout} s); start them first: dask worker {address} --nthreads 1"
            ) from None
        try:
            versions = client.run(_worker_version)
        except Exception as exc:
            raise ClusterError(
                f"a worker of {address!r} cannot run hybrid_rrt (install it there): "
                f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
            ) from None
        other = {w: v for w, v in versions.items() if v != hybrid_rrt.__version__}
        if other:
            raise ClusterError(
                f"workers of {address!r} run another hybrid_rrt than {hybrid_rrt.__version__}: "
                + ", ".join(f"{w} has {v}" for w, v in sorted(other.items()))
            )
        threads = client.nthreads()  # {worker address: threads}
        many = sorted(w for w, n in threads.items() if n > 1)
        if many and warn is not None:
            warn(
                f"{len(many)} of {len(threads)} workers run more than one thread; runs may share "
                "a process's environment (start them with --nthreads 1)"
            )
        # pure=False: every submission is a run of its own (no key sharing across sweeps)
        yield client.get_executor(pure=False)
    finally:
        with _quiet():
            client.close()
