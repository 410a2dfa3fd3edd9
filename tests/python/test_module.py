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


@pytest.fixture(scope="module")
def cli_extract(tmp_path_factory):
    """The program's extract of the built-in device without Navier-Stokes."""
    out = tmp_path_factory.mktemp("cli") / "extract"
    subprocess.run([EXE, "extract", "-o", str(out), "-q", "--no-navier-stokes", "--no-plots"],
                   check=True, capture_output=True)
    return out


@pytest.fixture(scope="module")
def built_in_model():
    return microcomp.lumped_model(microcomp.default_device(), navier_stokes=False)


def test_lumped_model_inputs_are_parameters_json_lumped_inputs(cli_extract, built_in_model):
    written = json.loads((cli_extract / "parameters.json").read_text())["lumped_inputs"]
    inputs = built_in_model.inputs
    assert len(inputs) == len(written)
    for mine, theirs in zip(inputs, written):
        assert (mine.component, mine.quantity, mine.unit, mine.source) == (
            theirs["component"], theirs["quantity"], theirs["unit"], theirs["source"])
        assert mine.value == theirs["value"], (mine.component, mine.quantity)
    stiffness = [i for i in inputs if i.quantity == "stiffness"][0]
    assert built_in_model.valves[0].stiffness == stiffness.value


def test_stage_results_equal_parameters_json(cli_extract):
    params = json.loads((cli_extract / "parameters.json").read_text())["parameters"]
    device = microcomp.default_device()
    plate = microcomp.valve_plates(device)[0].plate
    assert plate.stiffness == params["valve.stiffness"]["value"]
    assert plate.effective_mass == params["valve.effective_mass"]["value"]
    assert plate.model == "solid"
    diaphragm = microcomp.diaphragm(device)
    assert diaphragm.modes[0].frequency == params["diaphragm.f1"]["value"]
    assert diaphragm.clamped_capacitance == params["diaphragm.clamped_capacitance"]["value"]


def test_fluid_structure_and_gap_flow_stages_equal_the_programs(cli_extract):
    import numpy as np
    params = json.loads((cli_extract / "parameters.json").read_text())["parameters"]
    device = microcomp.default_device()
    valve = microcomp.valve_plates(device, fluid_structure=True)[0]
    assert valve.damping_ratio.value == params["valve.damping_ratio"]["value"]
    assert valve.film_load_per_pascal == params["valve.film_load_per_pascal"]["value"]
    tables = microcomp.gap_flow(device)
    written = np.genfromtxt(cli_extract / "valve_pressure_flow.csv", delimiter=",", names=True)
    mine = tables["valve_pressure_flow"]
    assert mine["pressure_drop"].shape == written.shape
    # The CSV holds 10 significant digits.
    assert np.allclose(mine["fixed_plate_flow"], written["fixed_plate_flow_m3s"], rtol=1e-9)


def test_loss_factor_stage_equals_the_programs(tmp_path):
    out = tmp_path / "ns"
    subprocess.run([EXE, "extract", str(PLANFORM), "-o", str(out), "-q", "--skip", "lumped",
                    "valve-fluid-structure", "--no-plots"], check=True, capture_output=True)
    params = json.loads((out / "parameters.json").read_text())["parameters"]
    device = microcomp.load_device(str(PLANFORM))
    valve = microcomp.loss_factors(device, microcomp.valve_plates(device))[0]
    assert valve.xi1.value == params["valve.loss_factor_viscous"]["value"]
    assert valve.xi2.value == params["valve.loss_factor_inertial"]["value"]
    assert valve.flow_coefficient.value == params["valve.flow_coefficient_navier_stokes"]["value"]
    assert valve.xi1.sigma > 0.0


def test_performance_curve_equals_the_programs(cli_extract, built_in_model):
    import numpy as np
    curve = np.genfromtxt(cli_extract / "performance_curve.csv", delimiter=",", names=True)
    back = curve["back_pressure_Pa"]
    points = microcomp.performance_curve(built_in_model, list(back), threads=1)
    flows = np.array([p.outlet_mass_flow for p in points])
    assert all(p.converged for p in points)
    # At 0 Pa the inputs are the program's exactly: the CSV's 10 digits.
    assert flows[0] == pytest.approx(curve["outlet_mass_flow_kgs"][0], rel=1e-9)
    assert points[0].cycles == curve["cycles_"][0]
    # Elsewhere the CSV's back pressures are rounded to 10 digits; the solves agree
    # to the integration tolerance (rtol 1e-6, seat-event timing amplifying it).
    assert np.allclose(flows, curve["outlet_mass_flow_kgs"], rtol=1e-4, atol=0)
    # The power split is the CSV's, and the balance closes (lumped::EnergyBalance).
    e = points[0].energy
    assert e.flow_dissipation == pytest.approx(curve["flow_dissipation_W"][0], rel=1e-9)
    assert abs(e.residual) < 1e-3 * e.electrical_input
    single = microcomp.operating_point(built_in_model, 0.0)
    assert single.outlet_mass_flow == points[0].outlet_mass_flow
    assert len(single.valves) == 2 and len(single.nodes) == 1


def test_trace_arrays_have_the_right_shapes_and_units(built_in_model):
    import numpy as np
    sim = microcomp.trace(built_in_model, back_pressure=1000.0, cycles=2, samples=40)
    assert sim.periodic.converged
    assert all(a.shape == (81,) for a in sim.trace.values())
    assert sim.units["valve1_lift"] == "m" and sim.units["valve2_mass_flow"] == "kg/s"
    assert sim.units["chamber1_volume"] == "m^3" and sim.units["chamber1_drive_voltage"] == "V"
    # Two periods of the device's drive.
    period = 1.0 / built_in_model.stages[0].frequency
    assert sim.trace["time"][-1] == pytest.approx(2 * period, rel=1e-12)
    assert np.all(sim.trace["valve1_lift"] >= 0.0)


def test_fit_on_arrays_equals_the_programs_fit(tmp_path):
    import numpy as np
    data_file = SOURCE / "validation/examples/fit/ring_down.csv"
    out = tmp_path / "fit"
    subprocess.run([EXE, "fit", "ring-down", str(data_file), "-o", str(out)], check=True,
                   capture_output=True)
    written = json.loads((out / "fit.json").read_text())["fits"][0]
    header = data_file.read_text().splitlines()[0].split(",")
    table = np.genfromtxt(data_file, delimiter=",", skip_header=1)
    data = {name.strip(): table[:, k] for k, name in enumerate(header)}
    report = microcomp.fit("ring-down", data)
    fit = report.fits[0]
    assert fit.converged and report.all_converged
    assert [p.name for p in fit.parameters] == list(written["parameters"])
    for mine in fit.parameters:
        theirs = written["parameters"][mine.name]
        assert mine.unit == theirs["unit"]
        # The same doubles in, the same Ceres run: the same numbers to the last digit.
        assert mine.value == theirs["value"], mine.name
        assert mine.sigma == theirs["sigma"], mine.name
    covariance = fit.covariance
    n = len(fit.parameters)
    assert covariance.shape == (n, n)
    assert np.allclose(np.sqrt(np.diag(covariance)), [p.sigma for p in fit.parameters],
                       rtol=1e-12)
    assert written["correlation"]["names"] == [p.name for p in fit.parameters]
    rho = np.array(written["correlation"]["matrix"])
    sigma = np.array([p.sigma for p in fit.parameters])
    assert np.allclose(covariance, rho * np.outer(sigma, sigma), rtol=1e-15, atol=0)
    with pytest.raises(microcomp.InputError, match="displacement"):
        microcomp.fit("ring-down", {"time [s]": table[:, 0]})


def test_a_dict_device_is_checked_as_a_file_is():
    spec = microcomp.default_device().to_dict()
    assert spec["valves"][0]["plate_thickness"] == "100 um"
    again = microcomp.device_from_dict(spec)
    assert again.valve_names == ["su8-tether"]
    spec["valves"][0]["plate_thickness"] = "100 kg"
    spec["stages"][0]["dead_volume"] = "-1 mm^3"
    with pytest.raises(microcomp.InputError) as raised:
        microcomp.device_from_dict(spec, name="mine")
    message = str(raised.value)
    assert "valves[0].plate_thickness" in message and "stages[0].dead_volume" in message
    assert "mine:" in message


def test_ctrl_c_interrupts_a_long_solve_cleanly(built_in_model):
    import signal
    import threading
    import time
    # About a minute of maximum-pressure searches on one thread.
    frequencies = [500.0 + 50.0 * k for k in range(60)]
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="interrupted: periodic solve"):
        microcomp.frequency_sweep(built_in_model, frequencies, threads=1)
    stopped = time.monotonic() - start
    timer.join()
    assert stopped < 10.0  # one cycle's integration at most after the signal
    # The interpreter's own Ctrl-C is back, and the module solves again.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert microcomp.operating_point(built_in_model, 0.0).converged
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5.0)


def test_import_works_without_pythonpath_after_setup():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run = subprocess.run([sys.executable, "-c", "import microcomp; print(microcomp.__version__)"],
                         env=env, cwd="/", capture_output=True, text=True)
    assert run.returncode == 0, run.stderr + " (setup.sh puts the build tree on the path)"
    assert run.stdout.strip() == microcomp.__version__


def test_valve_stiffness_example_writes_a_real_png(tmp_path, cli_extract):
    import numpy as np
    example = SOURCE / "examples/python/valve_stiffness.py"
    run = subprocess.run([sys.executable, str(example), str(tmp_path)], capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    png = tmp_path / "valve_stiffness.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20000  # three drawn curves, not an empty canvas
    data = np.genfromtxt(tmp_path / "valve_stiffness.csv", delimiter=",", skip_header=1)
    assert data.shape == (4, 4)
    # The built-in width's solid k_v is the program's valve.stiffness (10 digits).
    params = json.loads((cli_extract / "parameters.json").read_text())["parameters"]
    built_in = data[np.isclose(data[:, 0], 0.163e-3, rtol=1e-9)][0]
    assert built_in[1] == pytest.approx(params["valve.stiffness"]["value"], rel=1e-9)
    assert built_in[3] == pytest.approx(params["valve.stiffness_beam_formula"]["value"], rel=1e-9)
    # A strip in bending: k_v grows with the arm width, the solid below the plate.
    assert np.all(np.diff(data[:, 1]) > 0) and np.all(data[:, 1] < data[:, 2])


def test_performance_example_writes_a_real_png(tmp_path, cli_extract):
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
    curve = np.genfromtxt(cli_extract / "performance_curve.csv", delimiter=",", names=True)
    assert data.shape == (curve.shape[0], 2)
    assert np.allclose(data[:, 0], curve["back_pressure_Pa"], rtol=1e-9)
    assert np.allclose(data[:, 1], curve["outlet_flow_sccm"], rtol=1e-9)


def test_sweep_returns_the_study_table(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(f"""study: 1
name: py-thickness
device: {PLANFORM}
skip: [navier-stokes, valve-fluid-structure, lumped]
sampling: grid
vary:
  - path: diaphragm.layers[0].thickness
    values: [0.15 mm, 0.21 mm]
outputs: [diaphragm.f1]
""")
    result = microcomp.sweep(str(study), str(tmp_path / "out"), threads=1)
    assert (result.points, result.run, result.ok, result.failed) == (2, 2, 2, 0)
    table = result.table
    assert list(table["status"]) == ["ok", "ok"]
    # The point at the device's own 0.21 mm is the device: extract's f1 (CSV: 10 digits).
    device = microcomp.load_device(str(PLANFORM))
    f1 = microcomp.extract(device, navier_stokes=False, fluid_structure=False,
                           lumped=False).parameters["diaphragm.f1"].value
    assert table["diaphragm.f1"][1] == pytest.approx(f1, rel=1e-9)
    assert table["diaphragm.f1"][0] < f1  # a thinner plate is softer: a lower resonance


def test_every_public_name_is_documented():
    for name in dir(microcomp):
        if name.startswith("_"):
            continue
        thing = getattr(microcomp, name)
        doc = (getattr(thing, "__doc__", "") or "").strip()
        assert len(doc) > 20, name
