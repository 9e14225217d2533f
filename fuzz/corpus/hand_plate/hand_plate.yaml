# Marker plate on the back of Pepper's right hand: what the simulator draws
# and what the hand tracker looks for.
#
# Plate frame m = URDF link RHandPlate: origin at the centre of the plate's
# marker face, x along the fingers, z out of the back of the hand (towards
# the camera). Units: m.
plate:
  link: RHandPlate
  size: [0.058, 0.056]          # along x, along y
# WhyCon-style roundels: black ring, white inner disc (reference code's
# targets: 12.73 mm outer, 5.22 mm inner diameter). The 4 centres are laid
# out without symmetry so that the 4 markers can be told apart.
roundels:
  outer_diameter: 0.01273
  inner_diameter: 0.00522
  # 6 mm of white between each ring and the plate's edge, so that a ring
  # never merges with the dark fingers or wrist in a grazing view.
  centres:
    - [ 0.016,  0.016]
    - [-0.016,  0.016]
    - [-0.016, -0.016]
    - [ 0.007, -0.016]
# The QR plate of the paper's comparison: one code, its 4 corners used as
# markers (top-left, top-right, bottom-right, bottom-left as seen in the
# texture).
qr:
  size: 0.040                   # side of the code itself (outer corners of the finder patterns);
                                # the plate's white around it is its quiet zone
  text: "vsgrasp hand"
# Pose of the hand grasp frame h (URDF link r_gripper) in the plate frame:
# mMh, so that cMh = cMm * mMh.
hand_frame:
  translation: [0.0, 0.0, -0.027]
  rpy: [0.0, 0.0, 0.0]
