# The Joule-Thomson cooler's supply (Sections 2.3, 7.1): 4:1, i.e. about 0.4 MPa
# from 0.1 MPa, with the built-in device's diaphragm, valves and drive, over
# its drive frequency and chamber dead volume, the later stages' drive phase,
# and 1, 2 or 4 stages in series (one drive frequency for all: stages at
# unrelated frequencies have no short common period).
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
  - path: stages[1].drive.phase  # against stage 1; the 1-stage candidates leave it
    range: {from: 0 deg, to: 360 deg}
  - path: stages[2].drive.phase
    range: {from: 0 deg, to: 360 deg}
  - path: stages[3].drive.phase
    range: {from: 0 deg, to: 360 deg}
search: {starts: 2, evaluations: 10, seed: 1}
