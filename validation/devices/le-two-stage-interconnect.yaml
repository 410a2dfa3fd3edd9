# microcomp device file, schema 1 (docs/device-schema.md).
# The fabricated two-stage compressor of S. T. Le's dissertation (Sections 5.4,
# 6.3) as it was built: two valves between the stages with the interconnect
# chamber between them (configuration B, Section 4.3.2, Figure 4-29). Same values
# as le-two-stage.yaml (configuration A, the model of Table 5-2) except the
# interconnect and stage 2's inlet valve.
schema: 1
name: le-two-stage-interconnect
description: >-
  Two-stage piezo micro gas compressor: two brass/PZT-5A unimorph stages in
  series, SU-8 tethered check valves, acrylic housing (Le, Sections 5.4 and 6.3).

diaphragm:                 # the same piezo disc in both stages (Section 5.4)
  edge: clamped            # Section 3.1.6, Figure 3-7(a)
  chamber_face: bottom
  layers:                  # bottom (chamber side) to top
    - name: plate
      material: brass      # Table 3-2: E = 110 GPa; Appendix A: nu = 0.27
      thickness: 0.21 mm   # Table 3-2, T_d
      radius: 10 mm        # Table 3-2, R_o
    - name: piezo
      material: PZT-5A     # Table 3-2: E = 63 GPa, d31 = 175e-12 C/N
      thickness: 0.21 mm   # Table 3-2, T_p
      radius: 7.5 mm       # Table 3-2, R_i
      piezo: true

valves:
  - name: su8-tether
    seat_hole_radius: 0.5 mm   # Table 3-6, r1
    plate_radius: 0.8 mm       # Table 3-6, r2
    plate_thickness: 100 um    # Table 3-6, t_v
    material: SU-8             # Section 3.2
    initial_gap: 10 um         # Table 3-6, h
    model: solid               # 3-D elasticity on its reference mesh, for final numbers
                               # (the default, coarse_solid, is 1 % stiffer; the plate models
                               # are 12-30 % too stiff for arms about as wide as thick)
    tether:                    # Section 3.2.5: 3 arms of 3 beams in series. The text gives no
      arms: 3                  # arm dimensions: this default is sized so that the solid model
      segments:                # gives k_v = 473 N/m (Section 4.1.3) with SU-8 at 4.02 GPa
                               # (0.127 mm, sized with the Kirchhoff plate, gives 336 N/m)
        - {length: 0.25 mm, width: 0.163 mm}                # radial, from the plate rim
        - {length: 1.2 mm, width: 0.163 mm, turn: 90 deg}   # tangential
        - {length: 0.25 mm, width: 0.163 mm, turn: -90 deg} # outward to the anchor
    lumped:
      stiffness: 473 N/m              # Section 4.1.3
      effective_mass: 7.49e-7 kg      # Table 3-10 (corrected unit)
      damping_ratio: 0.095            # Table 3-10
      restitution: 0.2                # Section 4.1.2
      discharge_coefficient: 0.7      # Appendix B
      flow_coefficient: 0.7           # Appendix B
      face_area: 2.01e-6 m^2          # Appendix B
      orifice_diameter: 0.5 mm        # Appendix B
      reverse_leak_coefficient: 2.45 sccm/kPa  # Section 5.3.3 (single-stage fit)

stages:
  - name: stage1
    stroke_volume: 4.8e-9 m^3    # Table 5-1 (Table 5-2 uses the same ratio for both stages)
    dead_volume: 7.86e-9 m^3     # Table 5-1
    inlet_valve: su8-tether
    outlet_valve: su8-tether
    drive:
      voltage_amplitude: 30 V    # Section 6.3: 60 Vpp
      frequency: 4.8 kHz         # Section 6.3: stage 1 tuned to 4.8 kHz
      phase: 0 deg               # not stated: separate function generators
  - name: stage2
    stroke_volume: 4.8e-9 m^3    # Table 5-1
    dead_volume: 7.86e-9 m^3     # Table 5-1
    inlet_valve: su8-tether      # the second valve of the interconnect (Figure 4-2(b))
    outlet_valve: su8-tether
    drive:
      voltage_amplitude: 30 V    # Section 6.3: 60 Vpp
      frequency: 5.26 kHz        # Section 6.3: stage 2 tuned to 5.26 kHz
      phase: 0 deg

# The device has a valve on each side of a small passage between the stages
# (Section 5.4); Section 6.3 blames that passage for stage 1's lower pressure
# rise (6.6 kPa against stage 2's 9.8 kPa).
interconnects:
  # The text gives no interconnect volume. Estimate: the passage between stage 1's
  # outlet valve and stage 2's inlet valve is machined like each chamber's own
  # ports, whose inlet and outlet holes make the dead volume of Table 5-1
  # (7.86e-9 m^3, Section 5.3.3, Figure 5-6): one valve pocket and port on each
  # side, i.e. about one chamber's dead volume. An assumption, not a measurement,
  # and the two-stage prediction is sensitive to it: calibrated on the single
  # stage (microcomp fit performance --free stroke,k_v --predict THIS_FILE), the
  # predicted maximum rise is 57, 25.1, 10.2 and 2.7 kPa for 0.5, 1, 2 and 5
  # times this volume (measured 18 kPa; configuration A gives 21.8 kPa).
  - config: B
    volume: 7.86e-9 m^3

gas:
  name: air
  viscosity: 1.983e-5 Pa s       # Appendix B
  density: 1.225 kg/m^3          # Appendix B
  polytropic_index: 1.401        # Appendix B
  ambient_pressure: 101.325 kPa  # Appendix B

measured:
  max_pressure_rise: 18 kPa      # Section 6.3
  max_flow: 32 sccm              # Section 6.3
