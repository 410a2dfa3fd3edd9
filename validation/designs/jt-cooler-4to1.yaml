# The Joule-Thomson cooler's supply (Sections 2.3, 7.1): 4:1, i.e. about 0.4 MPa
# from 0.1 MPa, with the built-in device's diaphragm, valves and drive, over
# its drive frequency and chamber dead volume and 1, 2 or 4 stages in series.
design: 1
name: jt-cooler-4to1
device: built-in
skip: [navier-stokes]
target:
  pressure_ratio: 4             # 405 kPa from the 101.3 kPa inlet, at zero flow
stages: [1, 2, 4]
vary:
  - path: stages[*].drive.frequency
    range: {from: 3 kHz, to: 9 kHz}
  - path: stages[*].dead_volume
    range: {from: 2e-9 m^3, to: 2e-8 m^3}
search: {starts: 2, evaluations: 10, seed: 1}
