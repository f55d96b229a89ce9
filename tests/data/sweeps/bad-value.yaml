# A value the base scenario refuses: 27 kg is not a speed (exit 2, at the value).
base: ../../../scenarios/bogie-27kmh-straight.yaml
parameters:
  vehicle.speed: [20 km/h, 27 kg]
