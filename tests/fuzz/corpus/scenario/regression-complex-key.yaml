name: f
/object: {mesh: cube.stl, mass_g: 50}
gripper: {urdf: gripper.urdf}
fingers:
  base:
    left: {shape: block, size_mm: [10, 20, 50]}
?   right: {shape: round, diameter_mm: 10, length_mm: 50}
grasp: {nominal: {xyz_mm: [0, 0, 20], rpy_deg: [180, 0, 0]}}
quality:
  evaluation: {grasps: 20, position_mm: 3, angle_deg: 8, distribution: gaussian}
experiments:
  sweeps:
    x_mm: {min: -4, step: 2, max: 4}
