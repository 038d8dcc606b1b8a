# An L-shaped block given only as an ASCII STL file (no OpenSCAD): exercises the plain-mesh path.
name: stlbox
description: L-shaped block (30 x 20 x 25 mm) from an STL file, pinched across its 20 mm width
seed: 3
object:
  mesh: lblock.stl
  mass_g: 40
fixture:
  mesh: ../common/plate.scad
gripper:
  urdf: ../common/parallel_gripper.urdf
  stroke_mm: 30
  force_n: 40
fingers:
  base:
    left:  {shape: block, size_mm: [10, 20, 50]}
    right: {shape: block, size_mm: [10, 20, 50]}
  tcp_depth_mm: 8
  method: ifm
# pinch the 30 mm long bottom leg across its 20 mm width (closing along y_O)
grasp:
  nominal: {xyz_mm: [21, 0, 12], rpy_deg: [180, 0, 90]}
quality:
  evaluation: {grasps: 10}
experiments:
  sweeps:
    x_mm: {min: -2, step: 1, max: 2}
