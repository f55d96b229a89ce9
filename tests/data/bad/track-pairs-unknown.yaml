# expect: <file>:6:16: simulation.track_pairs: 'sweep_and_prune' is not a way to find track pairs (expected broadphase or station)
# A way of finding track pairs that does not exist.
name: corpus-base
simulation:
  duration: 1 s
  track_pairs: sweep_and_prune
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
