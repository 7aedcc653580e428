"""Sweep execution: kernels agree with direct calls, backends agree bit for bit, the
store commits chunk by chunk and resumes losslessly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import rotbeam
from rotbeam.frequency import period_integral_frequency
from rotbeam.sweep import (
    QUANTITIES,
    DaskBackend,
    ProcessBackend,
    SerialBackend,
    StopRequest,
    SweepSpec,
    compute_sweep,
    open_results,
    parts_dir,
    plan,
    run_sweep,
)
from rotbeam.sweep.store import PartStore

GRID = {
    "axes": {
        "model": ["PM", "KM", "KPM", "CM"],
        "mode": [1, 2],
        "hub_radius_ratio": [0.0, 0.125],
        "speed_ratio": {"start": 0.0, "stop": 2.0, "num": 9},
        "amplitude": {"start": 0.0, "stop": 0.3, "num": 5},
    },
    "quantities": {
        "nonlinear_frequency": {"chunk_size": 37},
        "linear_frequency": {"chunk_size": 10},
        "free_linear_frequency": {"chunk_size": 50},
    },
}


@pytest.fixture(scope="module")
def grid_spec() -> SweepSpec:
    return SweepSpec.from_mapping(GRID)


@pytest.fixture(scope="module")
def serial(grid_spec) -> xr.Dataset:
    return compute_sweep(grid_spec, backend=SerialBackend())


def assert_bitwise_equal(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_identical(a, b)
    for name in a.data_vars:
        assert a[name].values.tobytes() == b[name].values.tobytes(), name


def test_dataset_layout(serial, grid_spec):
    ds = serial
    assert ds["frequency_ratio"].dims == (
        "model",
        "mode",
        "hub_radius_ratio",
        "speed_ratio",
        "amplitude",
    )
    assert ds["linear_frequency_ratio"].dims == ("model", "mode", "hub_radius_ratio", "speed_ratio")
    assert ds["hub_radius_ratio"].attrs["units"] == "1" and "units" in ds["speed_ratio"].attrs
    assert ds.attrs["sweep_spec_hash"] == grid_spec.hash
    assert ds.attrs["sweep_spec"] == grid_spec.canonical()
    assert ds.attrs["rotbeam_version"] == rotbeam.__version__
    flags = ds["frequency_status"].attrs["flag_meanings"].split()
    assert flags == list(QUANTITIES["nonlinear_frequency"].statuses)


def test_values_equal_direct_calls(serial):
    ds = serial
    beam = rotbeam.Blade.uniform(hub_radius=0.125 * rotbeam.TABLE2.length)
    for model, mode in (("PM", 1), ("KM", 2), ("KPM", 1)):
        eq = rotbeam.hub_beam_model(model, mode, beam).constant_speed(1.5)
        got = ds["frequency_ratio"].sel(
            model=model, mode=mode, hub_radius_ratio=0.125, speed_ratio=1.5
        )
        want = period_integral_frequency(
            eq.k1, eq.k3, eq.eps3, got["amplitude"].values
        ).frequency_ratio
        np.testing.assert_allclose(got.values, want, rtol=1e-14)
        lin = rotbeam.linear_frequencies(
            rotbeam.hub_beam_model(model, mode, beam), ds["speed_ratio"].values, hub="free"
        )
        np.testing.assert_allclose(
            ds["free_linear_frequency_squared_ratio"]
            .sel(model=model, mode=mode, hub_radius_ratio=0.125)
            .squeeze()
            .values,
            lin.frequency_squared_ratio,
            rtol=1e-14,
        )
    # the paper's headline number, PM mode 1, Omega = 1, small amplitude (docs/theory.md,
    # "Reference values for Table 2")
    pm = rotbeam.hub_beam_model("PM", 1, rotbeam.TABLE2).constant_speed(1.0)
    assert ds["linear_frequency_ratio"].sel(
        model="PM", mode=1, hub_radius_ratio=0.125, speed_ratio=1.0
    ).item() == pytest.approx(np.sqrt(pm.k1), rel=1e-12)


def test_nan_exactly_where_status_has_no_value(serial):
    for q in QUANTITIES.values():
        if q.status not in serial:
            continue
        valued = np.isin(serial[q.status].values, [q.statuses.index(s) for s in q.valued])
        for var in q.variables:
            assert np.array_equal(np.isnan(serial[var.name].values), ~valued), var.name
    cm = serial["linear_status"].sel(model="CM", mode=1, hub_radius_ratio=0.0)
    assert (cm.sel(speed_ratio=2.0) == 1).item()  # beyond CM's critical speed Omega = 1
    assert (cm.sel(speed_ratio=0.5) == 0).item()


def test_process_backend_equals_serial_bit_for_bit(grid_spec, serial):
    with ProcessBackend(2) as backend:
        assert_bitwise_equal(compute_sweep(grid_spec, backend=backend), serial)


def test_dask_local_cluster_equals_serial_bit_for_bit(grid_spec, serial):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ds = compute_sweep(grid_spec, backend=DaskBackend(client=client))
    assert_bitwise_equal(ds, serial)


@pytest.mark.slow
def test_dask_local_worker_processes_equal_serial(grid_spec, serial):
    pytest.importorskip("distributed")
    with DaskBackend(local_workers=2) as backend:
        assert_bitwise_equal(compute_sweep(grid_spec, backend=backend), serial)


def test_run_sweep_file_policy_and_resume(tmp_path, grid_spec, serial):
    out = tmp_path / "r.nc"
    first = run_sweep(grid_spec, out, backend=SerialBackend())
    assert first.complete and len(first.computed) == len(plan(grid_spec))
    assert not parts_dir(out).exists()
    assert_bitwise_equal(open_results(out), serial)
    data = out.read_bytes()
    with pytest.raises(rotbeam.InputError, match="exists .*--resume.*--force"):
        run_sweep(grid_spec, out, backend=SerialBackend())
    again = run_sweep(grid_spec, out, backend=SerialBackend(), resume=True)
    assert again.complete and again.computed == () and out.read_bytes() == data
    other = SweepSpec.from_mapping({**GRID, "quantities": {"nonlinear_frequency": {}}})
    with pytest.raises(rotbeam.InputError, match="different sweep"):
        run_sweep(other, out, backend=SerialBackend(), resume=True)
    forced = run_sweep(grid_spec, out, backend=SerialBackend(), force=True)
    assert len(forced.computed) == len(plan(grid_spec)) and out.read_bytes() == data


def test_interrupted_run_resumes_without_recomputing(tmp_path, grid_spec):
    """A stop request after a few chunks; the rerun computes exactly the rest."""
    reference = tmp_path / "ref.nc"
    run_sweep(grid_spec, reference, backend=SerialBackend())
    out = tmp_path / "r.nc"
    stop = StopRequest()
    count = []

    def progress(n):
        count.append(n)
        if len(count) == 5:
            stop.set("SIGTERM")

    first = run_sweep(grid_spec, out, backend=SerialBackend(), stop=stop, progress=progress)
    assert not first.complete and first.interrupted == "SIGTERM" and len(first.computed) == 5
    assert not out.exists()
    (parts_dir(out) / ".r.nc.junk.part").write_bytes(b"half a file")  # as after SIGKILL
    with pytest.raises(rotbeam.InputError, match="5 of .* chunks .* --resume"):
        run_sweep(grid_spec, out, backend=SerialBackend())
    second = run_sweep(grid_spec, out, backend=SerialBackend(), resume=True, keep_parts=True)
    assert second.complete and second.skipped_chunks == 5
    all_ids = {c.id for c in plan(grid_spec)}
    assert set(first.computed) | set(second.computed) == all_ids
    assert not set(first.computed) & set(second.computed)
    store = PartStore(out, grid_spec)
    runs = {store.meta(c)["run_id"] for c in plan(grid_spec) if c.id in first.computed}
    assert len(runs) == 1  # the first run's parts were not rewritten
    assert not list(parts_dir(out).glob(".*.part"))
    assert out.read_bytes() == reference.read_bytes()


def test_process_backend_drains_on_stop(tmp_path, grid_spec):
    stop = StopRequest()
    with ProcessBackend(2) as backend:
        first = run_sweep(
            grid_spec,
            tmp_path / "r.nc",
            backend=backend,
            stop=stop,
            progress=lambda n: stop.set("SIGINT"),
        )
        assert first.interrupted == "SIGINT"
        assert 1 <= len(first.computed) <= 2 * 2 + 1  # only the chunks in flight finished
        second = run_sweep(grid_spec, tmp_path / "r.nc", backend=backend, resume=True)
    assert second.complete and second.skipped_chunks == len(first.computed)


def test_spin_up_and_forced_response_quantities():
    spec = SweepSpec.from_mapping(
        {
            "axes": {
                "model": ["PM"],
                "hub_mass": [3.18, 10.0],
                "speed_ratio": [0.5],
                "damping": [0.01],
                "force": [0.005],
            },
            "quantities": {"spin_up": {"duration": 0.5}, "forced_response": {"harmonics": 3}},
        }
    )
    ds = compute_sweep(spec)
    from rotbeam.response import frequency_response
    from rotbeam.simulation import spin_up

    model = rotbeam.hub_beam_model("PM", 1, rotbeam.Blade.uniform(hub_mass=10.0))
    direct = spin_up(model, 0.5, duration=0.5).to_dict()
    got = ds.sel(model="PM", mode=1, hub_mass=10.0, speed_ratio=0.5).squeeze()
    assert got["spin_up_status"].item() == 0
    assert got["spin_up_frequency_ratio"].item() == direct["vibration_frequency_ratio"]
    assert got["spin_up_final_speed_ratio"].item() == direct["final_speed_ratio"]
    heavy = ds["spin_up_frequency_ratio"].sel(hub_mass=10.0).item()
    assert heavy < ds["spin_up_frequency_ratio"].sel(hub_mass=3.18).item()  # heavier hub
    curve = frequency_response(
        rotbeam.constant_speed_equation("PM", 1, 0.5), force=0.005, damping=0.01, harmonics=3
    )
    assert got["forced_peak_amplitude"].item() == curve.amplitude.max()
    assert got["forced_status"].item() == 0


@pytest.mark.slow
def test_reference_frequency_quantity():
    pytest.importorskip("exudyn")
    spec = SweepSpec.from_mapping(
        {
            "axes": {"speed_ratio": [1.0], "amplitude": [0.05]},
            "quantities": {"reference_frequency": {"options": {"periods": 2, "richardson": False}}},
        }
    )
    ds = compute_sweep(spec)
    value = ds["reference_frequency_ratio"]
    assert value.dims == ("mode", "hub_radius", "speed_ratio", "amplitude")  # no model
    status = ds["reference_status"].attrs["flag_meanings"].split()[ds["reference_status"].item()]
    assert status in ("ok", "mixed")  # "mixed" carries a value too
    assert value.item() == pytest.approx(1.1721, rel=0.01)  # docs/reference.md, A = 0.1


def test_a_kill_while_the_parts_folder_is_removed_leaves_it_recognisable(
    tmp_path, grid_spec, monkeypatch
):
    """The parts folder's manifest is removed last, so a run killed while cleaning up
    after writing the output leaves a folder the next run still knows as this sweep's
    (before, the manifest could go first and the next run refused the orphaned parts)."""
    out = tmp_path / "r.nc"
    run_sweep(grid_spec, out, backend=SerialBackend(), keep_parts=True)
    store = PartStore(out, grid_spec)
    real_unlink = Path.unlink
    calls = []

    def killed_after_two(self, *args, **kwargs):
        calls.append(self.name)
        if len(calls) > 2:
            raise KeyboardInterrupt  # the kill, mid-removal
        return real_unlink(self, *args, **kwargs)

    monkeypatch.setattr(Path, "unlink", killed_after_two)
    with pytest.raises(KeyboardInterrupt):
        store.discard()
    monkeypatch.undo()
    assert (parts_dir(out) / "manifest.json").exists() and "manifest.json" not in calls
    again = run_sweep(grid_spec, out, backend=SerialBackend(), resume=True)
    assert again.complete and not parts_dir(out).exists()
