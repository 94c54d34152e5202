"""Studies on Dask (issue 26): the same table as `bicycle study`, on a LocalCluster of two workers,
and a worker killed part way loses nothing and counts nothing twice."""

import os
import signal
import subprocess
import threading

import pandas as pd
import pytest

import bicycle_kane as bk

from test_errors import cli

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def same_table(frame, csv):
    """`frame` holds the CSV's columns and numbers exactly (errors as None against empty cells)."""
    expected = pd.read_csv(csv, keep_default_na=False, na_values=[""])
    assert list(frame.columns) == list(expected.columns)
    assert len(frame) == len(expected)
    for column in frame.columns:
        if column in ("set", "error"):
            got = frame[column].fillna("").tolist()
            want = expected[column].fillna("").astype(str).tolist()
            assert got == want, column
        else:
            got = frame[column].astype(float).tolist()
            want = expected[column].astype(float).tolist()
            # Bit for bit (NaN where a result is missing).
            assert [repr(x) for x in got] == [repr(x) for x in want], column


@pytest.mark.skipif(cli() is None, reason="the bicycle binary is not built")
def test_study_on_dask_is_the_command_lines_table(client, tmp_path):
    csv = tmp_path / "samples.csv"
    subprocess.run(
        [str(cli()), "study", "--params", "rigid", "--samples", "300", "--seed", "4",
         "--sample", "g=uniform:9.7:9.9", "--results", "critical-speeds,eig@5", "--out", str(csv)],
        check=True, capture_output=True,
    )
    frame = bk.study(
        "whipple", "rigid", samples=300, seed=4, sample={"g": ("uniform", 9.7, 9.9)},
        results=["critical-speeds", "eig@5"], client=client, rows_per_task=37,
    )
    same_table(frame, csv)
    assert frame["weave"].between(4.8, 5.2).all()


@pytest.mark.skipif(cli() is None, reason="the bicycle binary is not built")
def test_grids_and_sets_are_the_command_lines_tables(client, tmp_path):
    grid = tmp_path / "grid.csv"
    subprocess.run(
        [str(cli()), "study", "--vary", "c=0.04:0.1:4", "--vary", "rf=0.3:0.35:3", "--out", str(grid)],
        check=True, capture_output=True,
    )
    frame = bk.study(vary={"c": (0.04, 0.1, 4), "rf": (0.3, 0.35, 3)}, client=client)
    same_table(frame, grid)
    pairs = tmp_path / "pairs.csv"
    subprocess.run(
        [str(cli()), "study", "--sets", "rigid+jason,stratos+jason,fisher+chris", "--out", str(pairs)],
        check=True, capture_output=True,
    )
    frame = bk.study(sets=["rigid+jason", "stratos+jason", "fisher+chris"], client=client)
    same_table(frame, pairs)
    assert "cannot reach the grips" in frame["error"][1]


def test_a_killed_worker_loses_nothing_and_counts_nothing_twice(client):
    kwargs = dict(samples=1200, seed=9, results=["critical-speeds", "hqm@5"])
    reference = bk.study("whipple", "rigid", client=client, rows_per_task=1200, **kwargs)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = threading.Event()

    def kill():
        os.kill(victim, signal.SIGKILL)
        killed.set()

    timer = threading.Timer(0.3, kill)
    timer.start()
    frame = bk.study("whipple", "rigid", client=client, rows_per_task=40, **kwargs)
    timer.join()
    assert killed.is_set()
    assert frame["row"].tolist() == list(range(1200))
    pd.testing.assert_frame_equal(frame, reference)
    # The nanny restarted the worker: two again.
    client.wait_for_workers(2, timeout=60)


def test_without_a_client_a_local_cluster_is_started():
    frame = bk.study(vary={"g": (9.0, 10.0, 3)})
    assert frame["g"].tolist() == [9.0, 9.5, 10.0]
    assert frame["error"].isna().all()


def test_systems_pickle_for_the_workers(client):
    import pickle

    system = bk.System("whipple", "rigid", set={"g": 9.7})
    again = pickle.loads(pickle.dumps(system))
    assert again.critical_speeds() == system.critical_speeds()
    remote = client.submit(lambda s: s.critical_speeds()["weave"], system).result()
    assert remote == system.critical_speeds()["weave"]


def test_a_bad_study_is_one_sentence():
    with pytest.raises(bk.BicycleError, match="exactly one of --vary"):
        bk.study(samples=10, sets="builtin-pairs")
