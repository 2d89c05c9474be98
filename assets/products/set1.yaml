# Object set 1: the seven objects of the paper's Figure 2a, purposely different in size and shape.
# Dimensions and masses are ours, chosen to match common supermarket items of each kind; the
# product frame O has its origin at the centre of the base on the support plane, z up.
# friction: sliding coefficient of the product's surface (cardboard ~0.6, PET ~0.45, glass ~0.35).
# surface (optional): near-infrared albedo and specular share for the depth camera's material holes
# (docs/world.md); omitted: matte printed cardboard, {albedo: 0.6, specular: 0}.
set: 1
description: "Figure 2a: basin, small box, coke bottle, bottle with a handle, spray bottle, large box, glass"
products:
  - label: basin
    name: "large plastic basin, 320 mm rim"
    symmetry: axisymmetric
    mass_kg: 0.35
    friction: 0.45
    parts:
      - type: lathe   # outer wall up to the rim, then back down the inside; 4 mm wall
        profile: [[0.120, 0.0], [0.160, 0.125], [0.160, 0.130], [0.156, 0.130], [0.116, 0.004], [0.0, 0.004]]
  - label: small_box
    name: "tea box"
    symmetry: box
    mass_kg: 0.15
    friction: 0.60
    parts:
      - {type: box, size: [0.10, 0.06, 0.15]}
  - label: coke_bottle
    name: "0.5 l PET soft-drink bottle"
    symmetry: axisymmetric
    mass_kg: 0.55
    friction: 0.45
    surface: {albedo: 0.4, specular: 0.3}  # glossy PET and film label
    parts:
      - type: lathe
        profile: [[0.030, 0.0], [0.0325, 0.01], [0.0325, 0.12], [0.026, 0.15], [0.014, 0.18], [0.015, 0.183], [0.015, 0.205], [0.0, 0.205]]
  - label: handle_bottle
    name: "detergent bottle with a handle"
    symmetry: none
    mass_kg: 0.80
    friction: 0.45
    parts:
      - type: lathe
        profile: [[0.045, 0.0], [0.045, 0.19], [0.02, 0.22], [0.02, 0.245], [0.0, 0.245]]
      - {type: handle, pos: [0.038, 0.0, 0.14], major_radius: 0.04, minor_radius: 0.009}
    grasp_frame: {pos: [0.0, 0.0, 0.10], yaw_deg: 0}
  - label: spray_bottle
    name: "trigger spray bottle"
    symmetry: none
    mass_kg: 0.50
    friction: 0.45
    parts:
      - {type: box, size: [0.085, 0.05, 0.17]}
      - {type: cylinder, pos: [0.0, 0.0, 0.17], radius: 0.015, height: 0.02}
      - {type: box, pos: [0.01, 0.0, 0.19], size: [0.06, 0.03, 0.04]}
      - {type: box, pos: [0.05, 0.0, 0.205], size: [0.025, 0.015, 0.012]}
    grasp_frame: {pos: [0.0, 0.0, 0.09], yaw_deg: 0}
  - label: large_box
    name: "cereal box"
    symmetry: box
    mass_kg: 0.50
    friction: 0.60
    parts:
      - {type: box, size: [0.25, 0.08, 0.30]}
  - label: glass
    name: "small drinking glass"
    symmetry: axisymmetric
    mass_kg: 0.20
    friction: 0.35
    surface: {albedo: 0.15, specular: 0.5}  # tinted glass: little diffuse return, glare
    parts:
      - type: lathe   # 3 mm wall, 6 mm base
        profile: [[0.030, 0.0], [0.037, 0.10], [0.034, 0.10], [0.027, 0.006], [0.0, 0.006]]
