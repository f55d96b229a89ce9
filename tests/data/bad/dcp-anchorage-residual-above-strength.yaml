# expect: <file>:24:79: containment[0].anchorage.residual: 300000 N is out of range (expected 0 N <= residual <= 259000 N)
# A DCP anchorage whose residual capacity exceeds its strength.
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
  - {type: 1, start: 30 m, end: 90 m, anchorage: {strength: 259 kN, residual: 300 kN}}
