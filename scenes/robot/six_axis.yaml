# The generic six-axis arm of six_axis.xml with the sensorized gripper (docs/world.md, "Robots").
# Its names differ from the SIA5F's on purpose: the world reads them from here.
mjcf: six_axis.xml
arm:
  joints: [j1, j2, j3, j4, j5, j6]
  base_body: six_base
  ready_joints_rad: [-0.293, 0.166, 1.646, 2.544, 1.466, 1.297]   # the SIA5F's ready TCP pose, by the IK
  self_collision_exclusion: 2   # six_axis.xml's contact excludes: links up to two joints apart
tool:
  tcp_site: six_tcp
  flange_site: flange
  proximity_sites: [range_front, range_back, range_left, range_right]
gripper:
  body: six_gripper
  finger_joints: [jaw_a, jaw_b]
  pad_geoms: [soft_a, soft_b]
  pad_sites: [soft_a, soft_b]
