# Yaskawa Motoman SIA5F with the sensorized parallel gripper: which parts of sia5f.xml the world,
# the planner and the controllers use (docs/world.md, "Robots").
mjcf: sia5f.xml
arm:
  joints: [S, L, E, U, R, B, T]        # base to tip; each has a position servo of the same name
  base_body: base_link
  ready_joints_rad: [0, 0, 0, 0, 0, -1.2, 0]   # above the tray, tool tilted down
  # The capsule links overlap up to three joints apart (sia5f.xml's contact excludes): the
  # planner's self-collision check skips those pairs.
  self_collision_exclusion: 3
tool:
  tcp_site: tcp
  flange_site: tool0
  proximity_sites: [prox1, prox2, prox3, prox4]   # paper Figure 19
gripper:
  body: gripper
  finger_joints: [finger_left, finger_right]
  pad_geoms: [pad_left, pad_right]
  pad_sites: [pad_left, pad_right]
