# A target the built-in device can meet: a zero-flow pressure ratio of 1.03
# (it reaches about 1.05 at its 5.8 kHz drive), searching the drive frequency.
design: 1
name: built-in-frequency
device: built-in
skip: [navier-stokes]           # as extract --skip: C_f from the device file
target:
  pressure_ratio: 1.03          # P_out / P_in at zero flow
vary:
  - path: stages[*].drive.frequency
    range: {from: 3 kHz, to: 9 kHz}
search: {starts: 2, evaluations: 8, seed: 1}
