# expect: <file>:9:43: track.alignment[1].radius: -300 m is out of range (expected radius > 0 m)
# A curve of negative radius (the direction says which way it turns).
name: corpus-base
simulation:
  duration: 1 s
track:
  alignment:
    - {type: straight, length: 20 m}
    - {type: curve, length: 50 m, radius: -300 m, direction: right}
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
