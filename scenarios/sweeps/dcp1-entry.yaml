# Where must a DCP Type 1 begin, and does a flared entry help? The wagon
# of scenarios/wagon-52kmh-dcp1.yaml with its wall starting 28-32 m (the
# device's plateau ends at 29.3 m; the leading wheelset leaves its rails
# around x = 29 m), blunt or with a 3 m x 350 mm entry flare, each with 6
# random device positions within one sleeper spacing (0.65 m) around 27 m:
# 5 x 2 x 6 = 60 cases of 2.5 s. docs/derailment.md "Wall ends" has the
# result.
name: dcp1-entry
base: ../wagon-52kmh-dcp1.yaml
set:
  cameras: "[]"                # no frames in a sweep
  expect: "null"               # the base's limits are for its wall from 10 m
parameters:
  containment[0].start: [28 m, 29 m, 30 m, 31 m, 32 m]
  containment[0].entry_flare: ["null", "{length: 3 m, offset: 350 mm}"]
  derailment_device.position: {uniform: [26.675 m, 27.325 m]}
samples: 6
seed: 1
envelopes: [wheelset_1.y, wheelset_2.y, dcp_1.force]
