# A parameter sweep (docs/sweeps.md): the paper's flat floor (configs/paper/flat.yaml)
# for every combination of four vehicle masses and six slopes, 24 runs, each a full
# co-simulation of its own. `cosim sweep configs/examples/sweep_mass_slope.yaml --out DIR`
# writes DIR/sweep.csv (one row per run: its values, exit code and every figure of its
# summary.json) and DIR/runs/<index>/; `cosim plot DIR` draws each figure against each
# parameter. Where the motor's force at stall (2.8 N) does not overcome the slope and the
# rolling resistance, the vehicle stays where it is: its top speed is 0.
sweep: mass-slope
scenario: ../paper/flat.yaml
grid:
  components.vehicle.mass_kg: [0.8, 1.2, 1.6, 2.0]
  components.terrain.segments[0].slope_deg: [-5, -3, -1, 1, 3, 5]
