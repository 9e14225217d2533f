# Marker plate on the back of Pepper's right hand: what the simulator draws
# and what the hand tracker looks for.
#
# Plate frame m = URDF link RHandPlate: origin at the plate centre, x along
# the fingers, z out of the back of the hand (towards the camera). Units: m.
plate:
  link: RHandPlate
  size: [0.058, 0.056]          # along x, along y
# WhyCon-style roundels: black ring, white inner disc (reference code's
# targets: 12.73 mm outer, 5.22 mm inner diameter). The 4 centres are laid
# out without symmetry so that the 4 markers can be told apart.
roundels:
  outer_diameter: 0.01273
  inner_diameter: 0.00522
  centres:
    - [ 0.018,  0.017]
    - [-0.018,  0.017]
    - [-0.018, -0.017]
    - [ 0.010, -0.017]
# The QR plate of the paper's comparison: one code, its 4 corners used as
# markers (top-left, top-right, bottom-right, bottom-left as seen in the
# texture).
qr:
  size: 0.040                   # side of the code including its quiet zone
  text: "vsgrasp hand"
# Pose of the hand grasp frame h (URDF link r_gripper) in the plate frame:
# mMh, so that cMh = cMm * mMh.
hand_frame:
  translation: [0.005, 0.0, -0.0265]
  rpy: [0.0, 0.0, 0.0]
