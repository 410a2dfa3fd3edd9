# microcomp device file, schema 1 (docs/device-schema.md).
# A new design as a user first draws it: the single-stage compressor's geometry
# with no lumped block and no stroke volume. Every lumped input comes from the
# solvers (plate FE, fluid-structure, Navier-Stokes, diaphragm) or a documented
# default (restitution 0.2, no reverse leak, curtain diameter 2 r1).
schema: 1
name: planform-no-lumped
description: >-
  Single-stage piezo micro gas compressor: brass/PZT-5A unimorph diaphragm,
  SU-8 tethered check valves, acrylic housing (Le, Sections 5.3 and 6.2).

diaphragm:
  edge: clamped            # Section 3.1.6, Figure 3-7(a): fixed at the outer radius
  chamber_face: bottom     # the chamber is on the brass side
  layers:                  # bottom (chamber side) to top
    - name: plate
      material: brass      # Table 3-2: E = 110 GPa; Appendix A: nu = 0.27
      thickness: 0.21 mm   # Table 3-2, T_d
      radius: 10 mm        # Table 3-2, R_o
    - name: piezo
      material: PZT-5A     # Table 3-2: E = 63 GPa, d31 = 175e-12 C/N; Appendix A: nu = 0.3
      thickness: 0.21 mm   # Table 3-2, T_p
      radius: 7.5 mm       # Table 3-2, R_i
      piezo: true
  # Bond (epoxy, 5.17 GPa) and silver electrodes (40 GPa) have zero thickness in
  # the Appendix A script and are left out here, as in the FEA (Section 3.1.6).

valves:
  - name: su8-tether
    seat_hole_radius: 0.5 mm   # Table 3-6, r1
    plate_radius: 0.8 mm       # Table 3-6, r2
    plate_thickness: 100 um    # Table 3-6, t_v
    material: SU-8             # Section 3.2; density 1145 kg/m^3, Appendix B
    initial_gap: 10 um         # Table 3-6, h (gap left after release, Section 3.2.6)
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

stages:
  - name: stage1
    dead_volume: 7.86e-9 m^3     # Table 5-1 (inlet/outlet holes, Figure 5-6)
    inlet_valve: su8-tether
    outlet_valve: su8-tether
    drive:
      voltage_amplitude: 30 V    # Section 6.2: 60 Vpp sine
      frequency: 5.8 kHz         # Section 6.2: frequency of the maximum pressure rise
      phase: 0 deg

gas:
  name: air
  viscosity: 1.983e-5 Pa s       # Appendix B, mu
  density: 1.225 kg/m^3          # Appendix B, rhoair
  polytropic_index: 1.401        # Appendix B, n
  ambient_pressure: 101.325 kPa  # Appendix B, patm: the inlet reservoir

