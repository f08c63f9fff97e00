"""The Python module against the CLI and against known answers."""
import json
import math
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gdrag

SOURCE = Path(os.environ["GDRAG_SOURCE_DIR"])
BINARY = os.environ["GDRAG_BINARY"]
IMU = SOURCE / "examples" / "imu"


def synthetic_impact(path: Path, v0=1.2, cgd=1.2, rho=70.0, d=0.032, m=0.01572, dt=1e-4):
    """m dv/dt = -gamma v^2 at g = 0 in closed form, entering the bed at t = 0.01 s."""
    gamma = cgd * rho * math.pi * d * d / 4
    t = np.arange(0.0, 0.2, dt)
    tau = np.clip(t - 0.01, 0.0, None)
    speed = v0 / (1 + gamma * v0 * tau / m)
    depth = m / gamma * np.log1p(gamma * v0 * tau / m) + np.minimum(t - 0.01, 0.0) * v0
    columns = {"time": t, "z": -depth, "vz": -speed}
    meta = {"mass": m, "diameter": d, "bulk_density": rho, "gravity": 0.0, "surface_z": 0.0}
    gdrag.write_trajectory(path, columns, meta)
    return gamma


def test_trajectory_round_trip_and_z_alone(tmp_path):
    gamma = synthetic_impact(tmp_path / "t.csv")
    columns, meta = gdrag.read_trajectory(tmp_path / "t.csv")
    assert meta["bulk_density"] == 70.0
    assert set(columns) == {"time", "x", "y", "z", "vx", "vy", "vz"}
    assert np.all(columns["x"] == 0.0) and columns["z"].shape == (2000,)
    gdrag.write_trajectory(tmp_path / "u.csv", columns, meta)
    again, _ = gdrag.read_trajectory(tmp_path / "u.csv")
    for name in columns:
        np.testing.assert_array_equal(again[name], columns[name])
    assert gamma > 0
    with pytest.raises(gdrag.Error, match="go together"):
        gdrag.write_trajectory(tmp_path / "v.csv", {"time": [0.0], "x": [0.0], "z": [0.0]})


def test_fit_gives_the_cli_fit(tmp_path):
    synthetic_impact(tmp_path / "t.csv")
    subprocess.run([BINARY, "fit", str(tmp_path / "t.csv"), "--out", str(tmp_path / "FIT.json")],
                   check=True, capture_output=True)
    cli = json.loads((tmp_path / "FIT.json").read_text())
    from_path = gdrag.fit(tmp_path / "t.csv")
    from_arrays = gdrag.fit(gdrag.read_trajectory(tmp_path / "t.csv"))
    for key in ("gamma", "gamma_err", "cgd", "cgd_err", "v0", "onset_time", "kappa"):
        assert from_path[key] == cli[key], key
        assert from_arrays[key] == cli[key], key
    # The closed-form motion is fitted to its C_gd (sampling and the onset cost < 0.5 %).
    assert from_path["cgd"] == pytest.approx(1.2, rel=5e-3)
    with_flags = gdrag.fit(tmp_path / "t.csv", bulk_density=35.0)
    assert with_flags["cgd"] == pytest.approx(2 * from_path["cgd"], rel=1e-9)


def test_metawear_and_the_imu_chain():
    acc = gdrag.read_metawear(IMU / "accelerometer.csv")
    assert acc["x"].shape == acc["epoch_ms"].shape
    # At rest at the start: |a| = 1 g within the sensor's noise.
    magnitude = np.sqrt(acc["x"][:100] ** 2 + acc["y"][:100] ** 2 + acc["z"][:100] ** 2)
    assert np.median(magnitude) == pytest.approx(9.81, rel=0.02)
    run = gdrag.imu(IMU / "accelerometer.csv", IMU / "gyroscope.csv", mass=0.01572,
                    diameter=0.032, bulk_density=70)
    assert set(run["samples"]) == {"time", "ax", "ay", "az", "wx", "wy", "wz", "bridged"}
    assert run["phases"]["impact"] > run["phases"]["launch"] > run["phases"]["release"]
    columns, meta = run["trajectory"]
    assert meta["mass"] == 0.01572
    fit = gdrag.fit(run["trajectory"], onset=run["phases"]["impact"], depth_range=(0, 0.12))
    truth = json.loads((IMU / "truth.json").read_text())
    gamma = truth["drag"]
    # The examples' truth has C_gd = 1.2; the chain recovers γ to 1 % (docs/chain.md).
    assert fit["gamma"] == pytest.approx(gamma, rel=0.01)
    with pytest.raises(gdrag.Error, match="swapped"):
        gdrag.imu(IMU / "gyroscope.csv", IMU / "accelerometer.csv")


def test_predict_is_the_closed_form_at_zero_gravity():
    p = gdrag.predict(gravity=0.0, bulk_density=70.0, diameter=0.032, mass=0.01572, v0=1.5,
                      cgd=1.2)
    gamma = 1.2 * 70.0 * math.pi * 0.032 ** 2 / 4
    assert p["gamma"] == pytest.approx(gamma, rel=1e-12)
    expected = 1.5 * np.exp(-gamma * p["depth"] / 0.01572)
    np.testing.assert_allclose(p["speed"], expected, rtol=1e-6)
    assert p["stop_time"] is None


def test_snapshot_and_fields(tmp_path):
    (tmp_path / "p.csv").write_text("x,y,z,radius,vx,vy,vz\n0,0,0,0.001,1,0,0\n"
                                    "0.0015,0,0,0.001,3,0,0\n")
    s = gdrag.read_snapshot(tmp_path / "p.csv", density=50.0)
    assert s["has_masses"] and s["contacts"] is None
    np.testing.assert_allclose(s["particles"]["mass"], 50.0 * 4 / 3 * math.pi * 1e-9)
    np.testing.assert_array_equal(s["particles"]["vx"], [1.0, 3.0])
    subprocess.run([BINARY, "cg", str(tmp_path / "p.csv"), "--density", "50", "--format", "csv",
                    "--out", str(tmp_path / "cg")], check=True, capture_output=True)
    fields = gdrag.read_fields(tmp_path / "cg" / "p.csv")
    assert {"x", "y", "z", "volume_fraction", "density"} <= set(fields)
    assert fields["volume_fraction"].max() > 0.1


def test_run_returns_the_summary(tmp_path):
    # One particle falling onto a plane for 100 steps (a seed of the config fuzz target).
    config = SOURCE / "tests" / "fuzz" / "corpus" / "config" / "particles.toml"
    summary = gdrag.run(config, out=tmp_path / "out", threads=1)
    assert summary["steps"] == 100
    assert (tmp_path / "out" / "particles.csv").exists()
    with pytest.raises(gdrag.Error, match="simulation.dtt"):
        gdrag.run(config, out=tmp_path / "bad", set=["simulation.dtt=1"])


def venv_python(path: Path, system_site_packages: bool) -> Path:
    """A virtual environment made from this interpreter (the module's), without pip: fast, and
    Debian's python3 makes one without python3-venv's ensurepip."""
    flags = ["--system-site-packages"] if system_site_packages else []
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", *flags, str(path)], check=True,
                   capture_output=True)
    return path / "bin" / "python"


def module_path_env():
    """The environment with the folder this process imported gdrag from as PYTHONPATH (the
    README's PYTHONPATH=build/release/python, made absolute)."""
    return {**os.environ, "PYTHONPATH": str(Path(gdrag.__file__).resolve().parent.parent)}


def test_the_readme_example_runs_in_a_venv_with_system_site_packages(tmp_path):
    readme = (SOURCE / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks, "README.md has no ```python example"
    # The README makes the venv that way: the module's interpreter, Debian's NumPy seen.
    assert "-m venv --system-site-packages" in readme
    python = venv_python(tmp_path / "venv", system_site_packages=True)
    done = subprocess.run([str(python), "-c", blocks[0]], cwd=SOURCE, env=module_path_env(),
                          text=True, capture_output=True)
    assert done.returncode == 0, done.stderr
    cgd = float(re.search(r"C_gd = ([0-9.]+) ±", done.stdout).group(1))
    # The record's truth is 1.2; the chain recovers it to 1 % (docs/chain.md).
    assert cgd == pytest.approx(1.2, rel=0.01)


def test_an_interpreter_without_numpy_is_told_which_to_use(tmp_path):
    python = venv_python(tmp_path / "bare", system_site_packages=False)
    done = subprocess.run([str(python), "-c", "import gdrag"], cwd=tmp_path,
                          env=module_path_env(), text=True, capture_output=True)
    assert done.returncode != 0
    assert "No module named 'numpy'" not in done.stderr, done.stderr
    assert "ImportError: gdrag: " in done.stderr and "has no NumPy" in done.stderr, done.stderr
    assert f"built for {sys.executable} (Python" in done.stderr, done.stderr
    assert f"{sys.executable} -m venv --system-site-packages .venv" in done.stderr, done.stderr


def test_gdrag_version_names_the_modules_interpreter():
    done = subprocess.run([BINARY, "version"], check=True, text=True, capture_output=True)
    assert f"Python module: for {sys.executable} (Python {platform.python_version()}, NumPy " \
        f"{np.__version__})" in done.stdout, done.stdout
    assert gdrag.Error.__module__ == "gdrag"


def test_ctrl_c_ends_a_run_as_keyboard_interrupt(tmp_path):
    import signal
    import threading
    # The demo's preparation lasts several seconds; SIGINT comes 1 s in, from another thread
    # while the run holds no GIL.
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="SIGINT"):
            gdrag.run(SOURCE / "examples" / "demo.toml", out=tmp_path / "demo")
    finally:
        timer.cancel()
    # Python's own handler is back, and a next run is not interrupted by the old request.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    config = SOURCE / "tests" / "fuzz" / "corpus" / "config" / "particles.toml"
    assert gdrag.run(config, out=tmp_path / "still")["steps"] == 100
