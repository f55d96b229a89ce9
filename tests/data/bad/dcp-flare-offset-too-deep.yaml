# expect: <file>:25:88: containment[0].entry_flare.offset: 0.4 m is out of range (expected 0 m < offset <= 0.35 m)
# A type 1 wall's flare sets both faces back: 0.4 m from a 0.8 m wall leaves nothing at its tip.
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
  - {type: 1, start: 40 m, end: 60 m, width: 0.8 m, entry_flare: {length: 3 m, offset: 0.4 m}}
