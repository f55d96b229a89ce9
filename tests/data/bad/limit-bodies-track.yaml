# expect: <file>:7:11: track.length: 153848 bodies and track objects (3 vehicle bodies, 30769 sleepers with 4 fasteners each) is more than the limit of 100000
# A 20 km track: over 30 000 sleepers with their fasteners.
name: corpus-base
simulation:
  duration: 1 s
track:
  length: 20 km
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
