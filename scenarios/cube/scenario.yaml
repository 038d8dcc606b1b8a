# A 30 mm cube pinched between two flat block fingers: the simplest grasp there is.
name: cube
description: 30 mm cube on a plate, top-down pinch with two 10 x 20 x 50 mm block fingers
seed: 7
object:
  mesh: cube.scad
  mass_g: 50
  pose: {xyz_mm: [0, 0, 0]}
fixture:
  mesh: ../common/plate.scad
material:
  friction_finger_object: 0.4
gripper:
  urdf: ../common/parallel_gripper.urdf
  stroke_mm: 40          # open gap 40 mm around a 30 mm cube
  force_n: 50
fingers:
  base:
    left:  {shape: block, size_mm: [10, 20, 50]}
    right: {shape: block, size_mm: [10, 20, 50]}
  tcp_depth_mm: 10
  method: ifm
  ifm:
    parameters:
      # The base's width is designed: 20 mm faces on the 30 mm cube see none of its edges across
      # the pads, so nothing pushes an offset part back along y; from 36 mm (30 + 2 x 3 mm of
      # uncertainty) the whole face lies in the imprint, with walls at its edges.
      width_left_mm:  {start: 20, min: 20, max: 44}
      width_right_mm: {start: 20, min: 20, max: 44}
# TCP 15 mm above the cube's bottom face, approaching straight down (z_T = −z_O).
grasp:
  nominal: {xyz_mm: [0, 0, 20], rpy_deg: [180, 0, 0]}
quality:
  evaluation: {grasps: 20, position_mm: 3, angle_deg: 8}
experiments:
  sweeps:
    x_mm: {min: -4, step: 2, max: 4}
    thz_deg: {min: -20, step: 10, max: 20}
engine:
  name: ode
