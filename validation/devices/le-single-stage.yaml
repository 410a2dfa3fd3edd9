# microcomp device file, schema 1 (docs/device-schema.md).
# The fabricated single-stage compressor of S. T. Le's dissertation (Sections 5.3,
# 6.2). Every value is traced to the table or section it comes from.
schema: 1
name: le-single-stage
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
    lumped:                           # The dissertation's values. Those a solver derives (k_v,
                                      # m_eff, zeta, C_d A_v, C_f) are replaced by the derived
                                      # ones unless listed under `use:`; extract reports the
                                      # performance with k_v, m_eff, zeta pinned beside it.
      stiffness: 473 N/m              # Section 4.1.3 (FEA, Figure 4-8)
      effective_mass: 7.49e-7 kg      # Table 3-10 (printed "749 ng": a unit slip, 749 ug)
      damping_ratio: 0.095            # Table 3-10 (transient FSI)
      restitution: 0.2                # Section 4.1.2
      discharge_coefficient: 0.7      # Appendix B, Cd (force on the plate, Eq. 4-18)
      flow_coefficient: 0.7           # Appendix B, Cd used as C_f (Eq. 4-12)
      face_area: 2.01e-6 m^2          # Appendix B, Aosurf (= pi r2^2)
      orifice_diameter: 0.5 mm        # Appendix B, dinlet (curtain area pi D z)
      reverse_leak_coefficient: 2.45 sccm/kPa  # Section 5.3.3: fitted to the measured
                                               # curve (Table 5-1/3-8 measured 0.147)

stages:
  - name: stage1
    stroke_volume: 4.8e-9 m^3    # Table 5-1: the zero-flow theory (Table 5-2) uses it; the lumped
                                 # model takes the diaphragm FE stroke at the drive instead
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

measured:
  max_pressure_rise: 9.5 kPa     # Section 6.2 (abstract rounds to 10 kPa)
  max_flow: 32 sccm              # Section 6.2, at zero back pressure
  frequency_at_max_pressure: 5.8 kHz  # Section 6.2: the drive was tuned to it
