# An undamped sphere (R = 10 mm) dropped from rest 0.1 m above a plane: free fall, then
# elastic rebounds (no damping); the wall force history is written every 10 steps.
name: sphere-drop-plane
model:
  ball_wall:
    effective_modulus_pa: 1.0e8
    stiffness_ratio: 1.0
    friction: 0.5
    normal_damping_ratio: 0.0
  gravity: [0, 0, -9.81]
particles:
  density_kg_m3: 2650
  list:
    - {position: [0, 0, 0.11], radius: 0.01}
walls:
  - name: floor
    type: plane
    normal: [0, 0, 1]
run:
  time_s: 0.3
output:
  directory: sphere-drop-plane-out
  wall_history_every: 10
  vtk_every: 2000
