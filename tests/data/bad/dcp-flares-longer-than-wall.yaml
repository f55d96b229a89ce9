# expect: <file>:25:90: containment[0].entry_flare.length: 15 m is out of range (expected the flares together no longer than the wall (20 m))
# A flare longer than its wall.
name: corpus-base
simulation:
  duration: 1 s
track:
  rail:
    profile: ../../../assets/profiles/60E1_1in40.prr
vehicle:
  speed: 10 m/s
  bogie:
    wheelbase: 1.8 m
    frame:
      mass: 1900 kg
      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}
    primary:
      coils:
        - {stiffness: 1 MN/m}
  wheelset:
    mass: 1200 kg
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}
    profile: ../../../assets/profiles/S1002.prw

containment:
  - {type: 2, start: 40 m, end: 60 m, offset: 1.0 m, width: 0.3 m, entry_flare: {length: 15 m, offset: 0.1 m}, exit_flare: {length: 10 m, offset: 0.1 m}}
