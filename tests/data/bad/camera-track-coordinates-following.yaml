# expect: <file>:26:18: cameras[0].coordinates: track coordinates place a fixed camera
# A camera that follows a body, placed by station.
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
cameras:
  - name: chase
    follow: bogie_1
    coordinates: track
    position: {x: -10 m, y: -5 m, z: 3 m}
    look_at: {x: 0 m, y: 0 m, z: 0.5 m}
