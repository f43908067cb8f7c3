"""The explicit bounds on what the library reads: a demonstration's duration, beams,
samples and static map (the C library's limits, read through appld.h), and the replay
cache's memory, estimated before it is built and refused past a limit the user can raise."""

import numpy as np
import pytest
from conftest import with_fields

import appld.demonstration
from appld import StaticMap
from appld.learn.replay import DEFAULT_MAX_CACHE_MB, ReplayCache, cache_limit_mb
from appld.native.demo import demo_limits, grid_limits


def test_the_limits_are_the_c_librarys():
    assert demo_limits() == (86400.0, 65536, 10_000_000)
    assert grid_limits() == (1e-4, 1e3, 2**28)


def test_a_demonstration_spanning_more_than_a_day_is_refused(curve_demo):
    # A wrong clock: the last command stamped a day after the first scan.
    cmd_times = curve_demo.cmd_times.copy()
    cmd_times[-1] = curve_demo.scan_times[0] + 86400.5
    with pytest.raises(ValueError, match="more than the limit of 86400 s"):
        with_fields(curve_demo, cmd_times=cmd_times)


def test_more_beams_than_the_limit_are_refused(curve_demo):
    n = len(curve_demo.scan_times)
    with pytest.raises(ValueError, match="65537 beams, more than the limit of 65536"):
        with_fields(curve_demo, ranges=np.ones((n, 65537)), angle_increment=1e-5)


def test_more_samples_than_the_limit_are_refused(curve_demo, monkeypatch):
    # 10^7 samples are 80 MB per array: the check is exercised with a lowered limit (the C
    # side's own check of the real one is in test_replay.cpp).
    monkeypatch.setattr(appld.demonstration, "demo_limits", lambda: (86400.0, 65536, 10))
    assert len(curve_demo.scan_times) == 141
    with pytest.raises(ValueError, match=r"scan_times has 141 samples, more than the limit of 10$"):
        with_fields(curve_demo)


@pytest.mark.parametrize(("resolution", "shape"), [(1e-5, (2, 2)), (2e3, (2, 2)), (0.05, (1, 2**28 + 1))])
def test_a_static_map_outside_the_grid_limits_is_refused(resolution, shape):
    with pytest.raises(ValueError, match=r"map_resolution must be within|more than the limit"):
        StaticMap(np.zeros(shape, np.uint8), resolution, (0.0, 0.0))


def test_the_cache_is_refused_past_its_limit_before_it_is_built(curve_demo):
    cache = ReplayCache(curve_demo, "dwa")
    # The estimate is an upper one: at least what the built cache holds.
    assert cache.estimated_bytes >= cache.memory_bytes > 0
    too_small = 0.5 * cache.estimated_bytes / 2**20
    with pytest.raises(ValueError, match=r"more than the limit of .* MB: raise it with APPLD_MAX_CACHE_MB"):
        ReplayCache(curve_demo, "dwa", max_cache_mb=too_small)
    assert ReplayCache(curve_demo, "dwa", max_cache_mb=2 * cache.estimated_bytes / 2**20).memory_bytes > 0


def test_the_cache_limit_comes_from_the_argument_then_the_environment(monkeypatch):
    monkeypatch.delenv("APPLD_MAX_CACHE_MB", raising=False)
    assert cache_limit_mb() == DEFAULT_MAX_CACHE_MB == 4096
    monkeypatch.setenv("APPLD_MAX_CACHE_MB", "0.001")
    assert cache_limit_mb() == 0.001
    assert cache_limit_mb(8192) == 8192
    for bad in ("lots", "0", "-5", "nan"):
        monkeypatch.setenv("APPLD_MAX_CACHE_MB", bad)
        with pytest.raises(ValueError, match="APPLD_MAX_CACHE_MB must be"):
            cache_limit_mb()
    with pytest.raises(ValueError, match="max_cache_mb must be"):
        cache_limit_mb(0)


def test_the_environment_limit_refuses_the_cache_bc_loss_builds(curve_demo, monkeypatch):
    monkeypatch.setenv("APPLD_MAX_CACHE_MB", "0.001")
    fresh = with_fields(curve_demo)  # not the session's demonstration, whose cache exists
    with pytest.raises(ValueError, match="APPLD_MAX_CACHE_MB"):
        appld.bc_loss(fresh, "dwa")
