"""The built-in device's performance curve by microcomp, against its measured end
points (Table 5-1: 32 sccm free flow, 9.5 kPa at zero flow), as a PNG.

    PYTHONPATH=build/python python3 examples/python/performance_curve.py [OUT_DIR]

Headless (Matplotlib's Agg backend). Writes OUT_DIR/performance_curve.png and the
data behind it, OUT_DIR/performance_curve.csv (back pressure [Pa], flow [sccm]).
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import microcomp  # noqa: E402


def main(out: pathlib.Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    # C_f from the device file (no Navier-Stokes): the curve in about 20 s.
    result = microcomp.extract(microcomp.default_device(), navier_stokes=False)
    curve = result.tables["performance_curve"]
    measured = result.tables["performance_measured"]
    assert result.units["performance_curve"]["outlet_flow"] == "sccm"

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(curve["back_pressure"] / 1e3, curve["outlet_flow"], "o-", label="microcomp (lumped)")
    ax.plot(measured["back_pressure"] / 1e3, measured["outlet_flow"], "s", ms=9,
            label="measured (Table 5-1)")
    ax.set_xlabel("back pressure [kPa]")
    ax.set_ylabel("outlet flow [sccm]")
    ax.set_title(f"le-single-stage, microcomp {microcomp.__version__}")
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "performance_curve.png", dpi=100)
    np.savetxt(out / "performance_curve.csv",
               np.column_stack([curve["back_pressure"], curve["outlet_flow"]]), delimiter=",",
               header="back_pressure [Pa],outlet_flow [sccm]", comments="", fmt="%.10g")
    max_rise = result.parameters["performance.max_pressure_rise"]
    print(f"max pressure rise {max_rise.value / 1e3:.3f} kPa, free flow "
          f"{curve['outlet_flow'][0]:.2f} sccm -> {out / 'performance_curve.png'}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "."))
