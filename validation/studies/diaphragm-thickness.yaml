# A first design study: how the brass plate's thickness and the piezo disc's
# radius set the diaphragm's stroke, blocking pressure and first resonance.
# `microcomp sweep validation/studies/diaphragm-thickness.yaml -o study`
study: 1
name: diaphragm-thickness
device: ../devices/le-single-stage.yaml
# Only the diaphragm, theory, valve-plate and gap-flow stages: seconds a point.
skip: [navier-stokes, valve-fluid-structure, lumped]
sampling: grid
vary:
  - path: diaphragm.layers[0].thickness
    range: {from: 0.1 mm, to: 0.3 mm, count: 5}
  - path: diaphragm.layers[1].radius
    values: [6 mm, 7.5 mm, 9 mm]
outputs:
  - diaphragm.stroke_volume_per_volt
  - diaphragm.blocking_pressure_at_drive
  - diaphragm.f1
  - diaphragm.stroke_volume_at_drive
