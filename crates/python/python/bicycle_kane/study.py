"""Studies of many parameter sets, split into Dask tasks: the table ``bicycle study`` writes.

A study is a spec (built by the command line's own parsers) and rows ``0..n``; row ``i`` depends on
``i`` alone, so the rows can be computed anywhere in any order. ``study`` splits them into tasks of
many rows each, runs them on a Dask cluster (a ``dask.distributed.LocalCluster`` of this machine's
cores when no client is given), and gathers them in order into one pandas table. A task is a pure
function of its spec and range: a worker that dies has its tasks rerun by the scheduler, and the
table is assembled by range, so nothing is lost or counted twice.
"""

from __future__ import annotations

import math
import os
from typing import Any, Mapping, Optional, Sequence, Union

from . import _native

__all__ = ["study", "study_rows"]


def study_rows(spec: str, start: int, stop: int):
    """Rows ``start..stop`` of the study ``spec`` on one thread, as a pandas ``DataFrame``: one
    Dask task's work."""
    import pandas as pd

    n, columns = _native.study_shape(spec)
    frame = pd.DataFrame(_native.study_rows(spec, start, stop, False), columns=columns)
    frame.index = pd.RangeIndex(start, start + len(frame))
    return frame


def _range(name: str, values: Any) -> str:
    start, stop, count = values
    return f"{name}={float(start)!r}:{float(stop)!r}:{int(count)}"


def _distribution(name: str, d: Any) -> str:
    kind, a, b = d
    return f"{name}={kind}:{float(a)!r}:{float(b)!r}"


def study(
    model: str = "whipple",
    params: str = "benchmark",
    *,
    vary: Optional[Mapping[str, Sequence[float]]] = None,
    samples: Optional[int] = None,
    seed: int = 1,
    sample: Optional[Mapping[str, Sequence[Any]]] = None,
    sets: Union[None, str, Sequence[str]] = None,
    results: Union[str, Sequence[str]] = "critical-speeds",
    max_speed: float = 10.0,
    set: Optional[Mapping[str, float]] = None,
    client: Any = None,
    rows_per_task: Optional[int] = None,
):
    """Run a study on Dask and return its table as a pandas ``DataFrame``, the same rows and
    numbers as ``bicycle study`` writes.

    Parameters
    ----------
    model, params, set
        The model and base parameter set, as ``System`` takes them (``params`` a name or a file).
    vary : dict, optional
        A grid: ``{"c": (0.04, 0.1, 4), ...}`` as ``--vary c=0.04:0.1:4`` (the last varying fastest).
    samples, seed : int, optional
        Samples of the set's uncertainties (``--samples``, ``--seed``); row ``i`` draws from its own
        stream of the seed.
    sample : dict, optional
        Stated distributions drawn in each sample: ``{"g": ("uniform", 9.7, 9.9), "k9": ("normal",
        128, 10)}``.
    sets : list of str or ``"builtin-pairs"``, optional
        Whole parameter sets, one per row (``builtin-pairs``: every built-in rider on every built-in
        bicycle).
    results : str or list of str
        ``critical-speeds``, ``eig@SPEED``, ``hqm@SPEED``.
    client : dask.distributed.Client, optional
        Where to run: ``Client("tcp://scheduler:8786")`` for a cluster. Without one, a
        ``LocalCluster`` of this machine's cores is started for the call and closed after it.
    rows_per_task : int, optional
        Rows per task (default: four tasks per worker, at most 10,000 rows each).

    Returns
    -------
    pandas.DataFrame
        Columns ``row``, the inputs, the results and ``error`` (``None``, or the sentence saying why
        that row's set failed); a missing result (a critical speed that does not exist) is NaN.
    """
    if isinstance(sets, str):
        sets_text = sets
    elif sets is not None:
        sets_text = ",".join(sets)
    else:
        sets_text = None
    spec = _native.study_spec(
        model,
        params,
        set,
        [_range(n, r) for n, r in (vary or {}).items()],
        samples,
        seed,
        [_distribution(n, d) for n, d in (sample or {}).items()],
        sets_text,
        results if isinstance(results, str) else ",".join(results),
        max_speed,
    )
    n, _ = _native.study_shape(spec)
    if client is None:
        from dask.distributed import Client, LocalCluster

        workers = max(1, os.cpu_count() or 1)
        with LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster, Client(cluster) as local:
            return _run(local, spec, n, rows_per_task)
    return _run(client, spec, n, rows_per_task)


def _run(client: Any, spec: str, n: int, rows_per_task: Optional[int]):
    """The study's table from tasks of ``rows_per_task`` rows on ``client``, in order."""
    import pandas as pd

    if rows_per_task is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        rows_per_task = max(1, min(10_000, math.ceil(n / (4 * workers))))
    if rows_per_task < 1:
        raise ValueError("rows_per_task must be at least 1")
    starts = list(range(0, n, rows_per_task))
    stops = [min(s + rows_per_task, n) for s in starts]
    # Pure: the same spec and range are the same task (its key), computed once even if retried.
    futures = client.map(study_rows, [spec] * len(starts), starts, stops, pure=True)
    parts = client.gather(futures)
    if not parts:
        return study_rows(spec, 0, 0)
    return pd.concat(parts)
