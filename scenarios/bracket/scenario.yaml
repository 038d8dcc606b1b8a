# The paper's bracket (SIMULTECH 2017, Table 1-2): an internal grasp. The round finger enters
# the U and the block finger presses on the outside of the left wall, pinching wall and bead.
name: bracket
description: U-bent sheet bracket, internal grasp of its beaded wall (paper's bracket task)
seed: 2017
object:
  mesh: bracket.scad
  mass_g: 50
  # the part sits in the fixture's 2 mm pocket, centred on the world origin
  pose: {xyz_mm: [-17.5, -15, -2]}
fixture:
  mesh: fixture.scad
material:
  friction_finger_object: 0.4     # printed plastic on plastic, Coulomb (paper)
  friction_object_fixture: 0.4
gripper:
  urdf: ../common/parallel_gripper.urdf
  stroke_mm: 20                   # paper
  force_n: 50                     # paper
fingers:
  base:
    left:  {shape: round, diameter_mm: 10, length_mm: 50}   # inside the bracket
    right: {shape: block, size_mm: [10, 10, 50]}             # outside, on the bead
  tcp_depth_mm: 10
  method: pfo
  pfo:
    script: pfo.scad
    parameters:                   # paper Table 2 start values; bounds are ours
      diameter_mm: {start: 10, min: 6, max: 14}
      width_mm:    {start: 10, min: 6, max: 20}
      cutwidth_mm: {start: 5, min: 2, max: 9}
      cutdepth_mm: {start: 5, min: 1, max: 8}
      cutangle_deg: {start: 45, min: 20, max: 80}
  ifm:
    cell_mm: 0.5
    parameters:                   # each finger touches after 7.5 of its 10 mm travel: depth <= 2.5
      depth_mm: {start: 1, min: 0, max: 2}
# TCP in the middle of the beaded wall (x = 2.5 mm), 22 mm up; approach from above (z_T = −z_O),
# closing axis x_T = −x_O so that the left (round) finger is inside the U.
grasp:
  nominal: {xyz_mm: [2.5, 15, 22], rpy_deg: [0, 180, 0]}
alignment:                        # paper Eq. 2; free axes: scenarios/README.md
  {w_lin: 1, w_ang: 0.25, epsilon: 1, free: [z]}
quality:
  weights: {S: 1, C: 0, R: 0, A: 1, W: 0.1, T: 0.01, V: 0.01}   # paper Eqs. 3-4
  evaluation: {grasps: 100, position_mm: 3, angle_deg: 8}
experiments:
  sweeps:                         # paper Table 1: 151 + 201 + 251 + 241 + 221 + 181 = 1246
    x_mm:    {min: -10, step: 0.1, max: 5}
    y_mm:    {min: -10, step: 0.1, max: 10}
    z_mm:    {min: -12.5, step: 0.1, max: 12.5}
    thx_deg: {min: -60, step: 0.5, max: 60}
    thy_deg: {min: -60, step: 0.5, max: 50}
    thz_deg: {min: -45, step: 0.5, max: 45}
optimizer: {name: nlopt, algorithm: nelder-mead, budget: 60}
engine:
  name: ode
