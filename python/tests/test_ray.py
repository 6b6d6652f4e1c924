"""`stablegrasp.distributed.sweep` on a local Ray cluster equals the local sweep."""

import numpy as np
import pytest

import stablegrasp as sg

import ray  # installed by `pip install "./python[ray]"` (python/ci.sh): never skipped

import stablegrasp.distributed as distributed

N = 100_000


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_ray_sweep_equals_the_local_sweep(local_ray):
    rng = np.random.default_rng(7)
    designs = {
        "Rph": rng.uniform(60.0, 250.0, N),
        "theta2_ml": rng.uniform(-1.0, 1.5, N),
        "Robj": rng.uniform(10.0, 60.0, N),
    }
    base = sg.Design(r1=10.0)
    far = distributed.sweep(designs, chunk_size=12_500, base=base, progress=False)
    here = sg.sweep(designs, base=base)
    assert set(far) == set(here)
    for key in here:
        assert far[key].dtype == here[key].dtype and far[key].shape == (N,)
        np.testing.assert_array_equal(far[key], here[key])
    assert np.count_nonzero(~np.isnan(here["stable_y"])) > 1000  # not a sweep of nothing


def test_ray_sweep_chunks_that_do_not_divide_the_designs(local_ray):
    designs = {"Robj": np.linspace(10.0, 60.0, 1001)}
    far = distributed.sweep(designs, chunk_size=97, progress=True)
    here = sg.sweep(designs)
    for key in here:
        np.testing.assert_array_equal(far[key], here[key])
    with pytest.raises(sg.DesignError, match="chunk_size"):
        distributed.sweep(designs, chunk_size=0)
