# Object set 2: eleven supermarket items A..K, geometrically similar to one another (paper,
# Figure 2b and section 5). C, D and F are boxes with large faces; G, H, I and J are small items;
# K is a cylinder of about 50 mm diameter; E, F, I and K are narrower than the gripper's 55 mm.
# Dimensions and masses are ours, chosen to match such items; box size is [length, width, height].
# surface (optional): near-infrared albedo and specular share for the depth camera's material holes
# (docs/world.md); omitted: matte printed cardboard, {albedo: 0.6, specular: 0}.
set: 2
description: "Figure 2b: eleven similar supermarket items"
products:
  - label: A
    name: "cracker box"
    symmetry: box
    mass_kg: 0.30
    friction: 0.60
    parts: [{type: box, size: [0.16, 0.06, 0.23]}]
  - label: B
    name: "rice box"
    symmetry: box
    mass_kg: 0.50
    friction: 0.60
    parts: [{type: box, size: [0.14, 0.07, 0.20]}]
  - label: C
    name: "large flat cereal box"
    symmetry: box
    mass_kg: 0.45
    friction: 0.60
    parts: [{type: box, size: [0.20, 0.06, 0.28]}]
  - label: D
    name: "biscuit box"
    symmetry: box
    mass_kg: 0.40
    friction: 0.60
    parts: [{type: box, size: [0.19, 0.065, 0.25]}]
  - label: E
    name: "narrow pasta box"
    symmetry: box
    mass_kg: 0.25
    friction: 0.60
    parts: [{type: box, size: [0.09, 0.045, 0.19]}]
  - label: F
    name: "flat muesli box"
    symmetry: box
    mass_kg: 0.35
    friction: 0.60
    parts: [{type: box, size: [0.17, 0.05, 0.24]}]
  - label: G
    name: "small tea box"
    symmetry: box
    mass_kg: 0.10
    friction: 0.60
    surface: {albedo: 0.08, specular: 0.0}  # black tea packaging, dark in the near infrared
    parts: [{type: box, size: [0.08, 0.06, 0.10]}]
  - label: H
    name: "food can"
    symmetry: axisymmetric
    mass_kg: 0.40
    friction: 0.40
    surface: {albedo: 0.5, specular: 0.7}  # tinplate can
    parts: [{type: cylinder, radius: 0.033, height: 0.11}]
  - label: I
    name: "spice box"
    symmetry: box
    mass_kg: 0.12
    friction: 0.60
    parts: [{type: box, size: [0.07, 0.045, 0.12]}]
  - label: J
    name: "stock-cube box"
    symmetry: box
    mass_kg: 0.10
    friction: 0.60
    parts: [{type: box, size: [0.09, 0.07, 0.07]}]
  - label: K
    name: "cylindrical snack tube"
    symmetry: axisymmetric
    mass_kg: 0.20
    friction: 0.50
    parts: [{type: cylinder, radius: 0.025, height: 0.16}]
