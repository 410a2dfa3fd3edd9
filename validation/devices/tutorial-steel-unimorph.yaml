# microcomp device file, schema 1 (docs/device-schema.md).
# The worked example of docs/tutorial.md: a design unlike the dissertation's, a
# smaller stainless-steel/PZT-4 unimorph with four-armed SU-8 valves, every
# lumped input left to the solvers.
schema: 1
name: tutorial-steel-unimorph
description: >-
  Tutorial device: 12 mm stainless-steel diaphragm with a PZT-4 disc, SU-8
  valves with four folded arms, one stage.

diaphragm:
  edge: clamped
  chamber_face: bottom
  layers:
    - name: plate
      material: stainless steel
      thickness: 0.1 mm
      radius: 6 mm
    - name: piezo
      material: PZT-4
      thickness: 0.127 mm
      radius: 4.5 mm
      piezo: true

valves:
  - name: su8-four-arm
    seat_hole_radius: 0.3 mm
    plate_radius: 0.6 mm
    plate_thickness: 60 um
    material: SU-8
    initial_gap: 8 um
    tether:
      arms: 4
      segments:
        - {length: 0.15 mm, width: 80 um}
        - {length: 0.6 mm, width: 80 um, turn: 90 deg}
        - {length: 0.15 mm, width: 80 um, turn: -90 deg}

stages:
  - name: stage1
    dead_volume: 2e-9 m^3
    inlet_valve: su8-four-arm
    outlet_valve: su8-four-arm
    drive:
      voltage_amplitude: 40 V
      frequency: 9 kHz
      phase: 0 deg

gas:
  name: air
  viscosity: 1.983e-5 Pa s
  density: 1.225 kg/m^3
  polytropic_index: 1.401
  ambient_pressure: 101.325 kPa
