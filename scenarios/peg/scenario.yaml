# A standing cylindrical peg between two flat block fingers: line contacts, the peg may roll.
name: peg
description: 20 mm x 40 mm peg standing on a plate, pinched from the side of its upper half
seed: 11
object:
  mesh: peg.scad
  mass_g: 30
fixture:
  mesh: ../common/plate.scad
gripper:
  urdf: ../common/parallel_gripper.urdf
  stroke_mm: 36
  force_n: 30
fingers:
  base:
    left:  {shape: block, size_mm: [10, 20, 50]}
    right: {shape: block, size_mm: [10, 20, 50]}
  tcp_depth_mm: 10
  method: ifm
grasp:
  nominal: {xyz_mm: [0, 0, 28], rpy_deg: [180, 0, 0]}
quality:
  evaluation: {grasps: 20}
experiments:
  sweeps:
    y_mm: {min: -4, step: 2, max: 4}
    thx_deg: {min: -10, step: 5, max: 10}
