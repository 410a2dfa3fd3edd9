"""A valve stiffness study: k_v of the built-in tethered valve against the width of
its arms, by the 3-D solid reference and by the planform plate model (Saint-Venant
torsion on the arms), beside the dissertation's beam formula (Eq. 3-29..3-32),
as a PNG.

    python3 examples/python/valve_stiffness.py [OUT_DIR]

Headless (Matplotlib's Agg backend). Writes OUT_DIR/valve_stiffness.png and the
data behind it, OUT_DIR/valve_stiffness.csv (arm width [m], k_v solid, plate and
beam formula [N/m]). The built-in width, 0.163 mm, is one of the points.
"""
import copy
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import microcomp  # noqa: E402

WIDTHS_MM = [0.08, 0.12, 0.163, 0.2]


def with_arm_width(spec: dict, width_mm: float, model: str) -> microcomp.Device:
    """The device with every arm segment `width_mm` wide and the valve's structure model."""
    spec = copy.deepcopy(spec)
    valve = spec["valves"][0]
    valve["model"] = model
    for segment in valve["tether"]["segments"]:
        segment["width"] = f"{width_mm} mm"
    return microcomp.device_from_dict(spec, name=f"arm width {width_mm} mm, {model}")


def stiffness(device: microcomp.Device) -> microcomp.ValvePlate:
    return microcomp.valve_plates(device)[0].plate


def main(out: pathlib.Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    spec = microcomp.default_device().to_dict()
    rows = []
    for w in WIDTHS_MM:
        solid = stiffness(with_arm_width(spec, w, "solid"))
        plate = stiffness(with_arm_width(spec, w, "plate"))
        rows.append((w * 1e-3, solid.stiffness, plate.stiffness, plate.beam_formula_stiffness))
        print(f"arm width {w:.3f} mm: k_v solid {solid.stiffness:.1f} N/m, plate "
              f"{plate.stiffness:.1f} N/m, beam formula {plate.beam_formula_stiffness:.1f} N/m")
    data = np.array(rows)
    np.savetxt(out / "valve_stiffness.csv", data, delimiter=",", fmt="%.10g",
               header="arm_width [m],k_v_solid [N/m],k_v_plate [N/m],k_v_beam_formula [N/m]",
               comments="")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    width_um = data[:, 0] * 1e6
    ax.plot(width_um, data[:, 1], "o-", label="3-D solid (wedges)")
    ax.plot(width_um, data[:, 2], "s--", label="planform plate, Saint-Venant torsion")
    ax.plot(width_um, data[:, 3], "^:", label="beam formula (Eq. 3-29..3-32)")
    ax.axvline(100.0, color="grey", lw=0.8)
    ax.text(101.0, ax.get_ylim()[1] * 0.9, "width = plate thickness", color="grey")
    ax.set_xlabel("arm width [um]")
    ax.set_ylabel("valve stiffness k_v [N/m]")
    ax.set_title("Built-in tethered SU-8 valve: k_v against arm width")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "valve_stiffness.png", dpi=120)


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/python"))
