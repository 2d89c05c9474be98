# Calibration scene: the reference box G alone at a measured pose on the tray, tray camera with noise.
name: calibration
seed: 3
object_set: 2
tray:
  products: [{label: G, xy: [0.55, 0.05], yaw_deg: 35}]
  require_visible: false
