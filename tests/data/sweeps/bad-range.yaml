# A range whose step is not of the parameter's dimension (exit 2, at the step).
base: ../../../scenarios/bogie-27kmh-straight.yaml
parameters:
  vehicle.speed: {from: 20 km/h, to: 30 km/h, step: 5 s}
