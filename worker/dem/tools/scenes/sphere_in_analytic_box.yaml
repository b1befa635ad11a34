# The same throw as sphere_in_stl_box.yaml inside the analytic box interior.
name: sphere-in-analytic-box
model:
  ball_wall:
    effective_modulus_pa: 1.0e8
    friction: 0.3
    normal_damping_ratio: 0.05
  gravity: [0, 0, -9.81]
particles:
  list:
    - {position: [0.05, 0.06, 0.15], radius: 0.01, velocity: [1.5, 0.9, 0.4]}
walls:
  - name: box
    type: box
    lo: [0, 0, 0]
    hi: [0.2, 0.2, 0.2]
run:
  time_s: 1.0
output:
  directory: sphere-in-analytic-box-out
  wall_history_every: 20
  vtk_every: 5000
