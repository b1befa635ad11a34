# A sphere thrown obliquely inside a closed 200 mm STL box (a container: normals point into the
# box) bounces off walls, edges and corners; compare with sphere_in_analytic_box.yaml.
name: sphere-in-stl-box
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
    type: mesh
    file: box_container_mm.stl
    unit: 0.001          # the file is in millimetres
    container: true
run:
  time_s: 1.0
output:
  directory: sphere-in-stl-box-out
  wall_history_every: 20
  vtk_every: 5000
