# Does a DCP keep the study's wagon in the 400 m curve (160 mm cant) when
# it over-speeds? The wagon of scenarios/wagon-R400-overspeed-dcp1.yaml,
# no device, onto a DCP Type 1 between the rails or a Type 3 outside both
# rails (as in -dcp1 and -dcp3), each at 10 random speeds between 230 and
# 250 km/h (its derailment speed on this curve is 230 km/h:
# wagon-R400-derailment-speed.yaml): 2 x 10 = 20 cases of 6 s. A
# derailment there is chaotic, so one run is one sample: this gives the
# fraction contained and the envelope of the design load per type, at the
# base's 0.0625 ms step, where the Type 3 outcome is converged
# (wagon-R400-overspeed-time-step.yaml shows it moving with the step).
# docs/alignment.md "Over-speed onto DCPs" has the result.
name: wagon-R400-overspeed-containment
base: ../wagon-R400-overspeed-dcp1.yaml
set:
  cameras: "[]"                # no frames in a sweep
  expect: "null"               # the base's limits are for its own speed and wall
parameters:
  containment:
    - "[{type: 1, offset: 0 m, width: 0.8 m, height: 0.20 m, start: 150 m, end: 700 m, load_cell_length: 5 m}]"
    - "[{type: 3, side: both, offset: 1.2 m, width: 0.25 m, height: 0.60 m, start: 150 m, end: 700 m, load_cell_length: 5 m}]"
  vehicle.speed: {uniform: [230 km/h, 250 km/h]}
samples: 10
seed: 1
envelopes: [wheelset_1.offset, wheelset_3.offset]
