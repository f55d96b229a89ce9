# expect: <file>:9:34: track.alignment[1].length: 2 m is out of range (expected length >= 3 m, the vehicle's length)
# A transition shorter than the vehicle that runs over it.
name: corpus-base
simulation:
  duration: 1 s
track:
  alignment:
    - {type: straight, length: 20 m}
    - {type: transition, length: 2 m}
    - {type: curve, length: 50 m, radius: 300 m, cant: 100 mm}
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
