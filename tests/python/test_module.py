"""The microcomp Python module against the program: the same numbers as
parameters.json to the last digit, and the same errors as exceptions."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

import microcomp

SOURCE = pathlib.Path(os.environ["MICROCOMP_SOURCE_DIR"])
EXE = os.environ["MICROCOMP_EXE"]
PLANFORM = SOURCE / "validation/devices/planform-no-lumped.yaml"


def test_version_is_the_programs():
    out = subprocess.run([EXE, "--version"], capture_output=True, text=True, check=True)
    assert microcomp.__version__ in out.stdout


def test_extract_equals_parameters_json_to_the_last_digit(tmp_path):
    device = microcomp.load_device(str(PLANFORM))
    result = microcomp.extract(device, navier_stokes=False, fluid_structure=False, lumped=False)
    params = result.parameters
    subprocess.run([EXE, "extract", str(PLANFORM), "-o", str(tmp_path / "out"), "-q", "--skip",
                    "navier-stokes", "valve-fluid-structure", "lumped", "--no-plots"],
                   check=True, capture_output=True)
    written = json.loads((tmp_path / "out/parameters.json").read_text())["parameters"]
    assert set(params) == set(written)
    for name, entry in written.items():
        assert params[name].value == entry["value"], name
        assert params[name].unit == entry["unit"], name


def test_a_bad_device_raises_input_error_with_its_location(tmp_path):
    text = PLANFORM.read_text().replace("thickness:", "thikness:", 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    with pytest.raises(microcomp.InputError) as raised:
        microcomp.load_device(str(bad))
    message = str(raised.value)
    assert str(bad) + ":" in message
    assert "did you mean 'thickness'?" in message
    assert isinstance(raised.value, ValueError)


def test_simulate_traces_are_numpy_arrays_equal_to_the_programs(tmp_path):
    import numpy as np
    device = microcomp.default_device()
    sim = microcomp.simulate(device, back_pressure=2000.0, frequency=1000.0, cycles=1,
                             samples=50, navier_stokes=False)
    time = sim.trace["time"]
    assert isinstance(time, np.ndarray) and time.shape == (51,)
    assert sim.units["time"] == "s" and sim.units["chamber1_pressure"] == "Pa"
    # One cycle of a 1 kHz drive in 50 equal steps, both ends.
    assert np.allclose(np.diff(time), 1e-3 / 50, rtol=1e-9)
    assert all(a.shape == (51,) for a in sim.trace.values())
    csv = tmp_path / "t.csv"
    subprocess.run([EXE, "simulate", "--frequency", "1 kHz", "--back-pressure", "2 kPa",
                    "--cycles", "1", "--samples", "50", "--no-navier-stokes", "-q",
                    "--trace", str(csv)], check=True, capture_output=True)
    table = np.genfromtxt(csv, delimiter=",", names=True)
    # The CSV holds 10 significant digits.
    pressure = table[table.dtype.names[1]]
    assert np.allclose(sim.trace["chamber1_pressure"], pressure, rtol=1e-9, atol=0)


def test_performance_example_writes_a_real_png(tmp_path):
    import numpy as np
    example = SOURCE / "examples/python/performance_curve.py"
    env = dict(os.environ)
    run = subprocess.run([sys.executable, str(example), str(tmp_path)], env=env,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    png = tmp_path / "performance_curve.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20000  # a drawn curve, not an empty canvas
    # The data behind it is the program's performance_curve.csv (its 10 digits).
    data = np.genfromtxt(tmp_path / "performance_curve.csv", delimiter=",", skip_header=1)
    out = tmp_path / "cli"
    subprocess.run([EXE, "extract", "-o", str(out), "-q", "--no-navier-stokes", "--no-plots"],
                   check=True, capture_output=True)
    curve = np.genfromtxt(out / "performance_curve.csv", delimiter=",", names=True)
    assert data.shape == (curve.shape[0], 2)
    assert np.allclose(data[:, 0], curve["back_pressure_Pa"], rtol=1e-9)
    assert np.allclose(data[:, 1], curve["outlet_flow_sccm"], rtol=1e-9)
