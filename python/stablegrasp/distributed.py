"""Design sweeps that scale out on Ray.

:func:`sweep` splits a sweep into chunks, runs each chunk as a Ray task (each task runs the
local, multi-threaded :func:`stablegrasp.sweep` on its worker) and puts the results back together
in order, so that the arrays are identical to the local sweep's. Ray is an optional dependency:
``pip install "./python[ray]"``.

On a cluster: ``ray start --head`` on one machine, ``ray start --address=HEAD:6379`` on the
others (each with this package installed), then ``sweep(designs, address="auto")`` from a
machine of the cluster.
"""

from __future__ import annotations

from typing import Dict, List, Mapping, Optional

import numpy as np

import stablegrasp

__all__ = ["sweep"]

_remote_chunk = None


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            'stablegrasp.distributed needs Ray: pip install "./python[ray]"'
        ) from e
    return ray


def _chunk_task():
    """The Ray task that sweeps one chunk (defined once, when Ray is first used)."""
    global _remote_chunk
    if _remote_chunk is None:
        ray = _ray()

        @ray.remote
        def sweep_chunk(columns: Dict[str, np.ndarray], base: stablegrasp.Design):
            return stablegrasp.sweep(columns, base=base)

        _remote_chunk = sweep_chunk
    return _remote_chunk


def _progress_bar(total: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="chunk", desc="sweep")


def sweep(
    designs: Mapping[str, "np.ndarray"],
    chunk_size: int = 10_000,
    address: Optional[str] = None,
    base: Optional[stablegrasp.Design] = None,
    progress: bool = True,
) -> Dict[str, np.ndarray]:
    """:func:`stablegrasp.sweep` on a Ray cluster, chunk by chunk; the same result.

    ``designs`` and ``base`` are as for :func:`stablegrasp.sweep`. The designs are cut into
    chunks of ``chunk_size`` (the last may be shorter), each sent to a Ray task. If Ray is not
    initialised yet, ``ray.init(address=address)`` connects: ``"auto"`` finds the cluster this
    machine belongs to (as after ``ray start --head``), ``None`` starts a local one; if it is,
    the sweep runs where it is connected. ``progress`` shows a progress bar over chunks (with
    tqdm installed).
    """
    ray = _ray()
    if not (isinstance(chunk_size, (int, np.integer)) and chunk_size > 0):
        raise stablegrasp.DesignError(
            "distributed.sweep: chunk_size = %r must be a positive integer" % (chunk_size,)
        )
    if base is None:
        base = stablegrasp.Design()
    columns = {k: np.ascontiguousarray(np.asarray(v, dtype=np.float64)) for k, v in designs.items()}
    lengths = {k: len(c) for k, c in columns.items()}
    if len(set(lengths.values())) > 1:
        raise stablegrasp.DesignError(
            "sweep: the arrays must have equal lengths, got "
            + ", ".join("%s: %d" % kv for kv in lengths.items())
        )
    n = next(iter(lengths.values()), 0)
    if not ray.is_initialized():
        ray.init(address=address)
    task = _chunk_task()
    base_ref = ray.put(base)
    starts = range(0, n, chunk_size)
    refs = [
        task.remote({k: c[s : s + chunk_size] for k, c in columns.items()}, base_ref)
        for s in starts
    ]
    bar = _progress_bar(len(refs), progress)
    pending: List = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        if bar is not None:
            bar.update(len(done))
    if bar is not None:
        bar.close()
    parts = ray.get(refs)
    if not parts:
        return stablegrasp.sweep({k: c[:0] for k, c in columns.items()}, base=base)
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
