# The paper's heatshield (SIMULTECH 2017, Tables 1 and 3): a long curved sheet part lying in a
# cradle, grasped from above on its two flanges by two 20 x 30 x 75 mm block fingers.
name: heatshield
description: curved sheet heatshield in a cradle, external pinch of its flanges (paper's heatshield task)
seed: 2017
object:
  mesh: heatshield.scad
  mass_g: 50
  # lying along world y with the U open upwards; profile centre at world z = 15
  pose: {xyz_mm: [-15, 50, 0], rpy_deg: [90, 0, 0]}
fixture:
  mesh: cradle.scad
material:
  friction_finger_object: 0.4
  friction_object_fixture: 0.4
gripper:
  urdf: ../common/parallel_gripper.urdf
  stroke_mm: 70                   # paper
  force_n: 50                     # paper
fingers:
  base:
    left:  {shape: block, size_mm: [20, 30, 75]}   # paper: 20 x 30 x 75 mm, both fingers
    right: {shape: block, size_mm: [20, 30, 75]}
  tcp_depth_mm: 5
  method: pfo
  pfo:
    script: pfo.scad
    parameters:                   # paper Table 3 start values; bounds are ours
      angle_deg:   {start: 20, min: 0, max: 60}
      width_mm:    {start: 30, min: 20, max: 40}
      dist_x_mm:   {start: 13, min: 5, max: 15}
      dist_y_mm:   {start: 13, min: 5, max: 30}
      radius_mm:   {start: 5, min: 0.5, max: 6}
      height_mm:   {start: 5, min: 1, max: 10}
      cutdepth_mm: {start: 15, fixed: true}
      cutwidth_mm: {start: 30, fixed: true}
  ifm:
    cell_mm: 0.5
# TCP between the flanges, 22 mm up the profile, half-way along the part; approach from above
# (z_T = −y_O), closing across the part (x_T = x_O).
grasp:
  nominal: {xyz_mm: [15, 22, 50], rpy_deg: [90, 0, 0]}
alignment:                        # paper Eq. 2; free axes: scenarios/README.md
  {w_lin: 1, w_ang: 0.25, epsilon: 1, free: [y]}
quality:
  weights: {S: 1, C: 0, R: 0, A: 1, W: 0.1, T: 0.01, V: 0.01}   # paper Eqs. 5-6
  evaluation: {grasps: 100, position_mm: 3, angle_deg: 8}
experiments:
  sweeps:                         # paper Table 1: 501 + 301 + 301 + 121 + 161 + 141 = 1526
    x_mm:    {min: -25, step: 0.1, max: 25}
    y_mm:    {min: -15, step: 0.1, max: 15}
    z_mm:    {min: -15, step: 0.1, max: 15}
    thx_deg: {min: -30, step: 0.5, max: 30}
    thy_deg: {min: -40, step: 0.5, max: 40}
    thz_deg: {min: -40, step: 0.5, max: 30}
optimizer: {name: nlopt, algorithm: nelder-mead, budget: 60}
engine:
  name: ode
