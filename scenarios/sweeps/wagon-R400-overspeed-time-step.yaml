# Is the answer of wagon-R400-overspeed-containment.yaml converged in the
# time step? The same 2 wall types x 10 random speeds (230-250 km/h, the
# same seed, so the same speeds), each at four steps: 80 cases of 6 s.
# The car leans out on its outer wheels and, on the Type 3, on the wall by
# its bogie frames: a marginal state, whose outcome moved with the step
# down to 0.0625 ms (contained 0, 0, 5, 10 of 10; and 10 of 10 at
# 0.03125 ms, measured once). docs/alignment.md "Over-speed onto DCPs"
# has the result; about 20 CPU minutes.
name: wagon-R400-overspeed-time-step
base: ../wagon-R400-overspeed-dcp1.yaml
set:
  cameras: "[]"                # no frames in a sweep
  expect: "null"               # the base's limits are for its own speed and wall
parameters:
  containment:
    - "[{type: 1, offset: 0 m, width: 0.8 m, height: 0.20 m, start: 150 m, end: 700 m, load_cell_length: 5 m}]"
    - "[{type: 3, side: both, offset: 1.2 m, width: 0.25 m, height: 0.60 m, start: 150 m, end: 700 m, load_cell_length: 5 m}]"
  simulation.time_step: [0.5 ms, 0.25 ms, 0.125 ms, 0.0625 ms]
  vehicle.speed: {uniform: [230 km/h, 250 km/h]}
samples: 10
seed: 1
envelopes: [wheelset_1.offset, wheelset_3.offset]
