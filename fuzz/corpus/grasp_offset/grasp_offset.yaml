# vsgrasp taught grasp (written by vsgrasp-servo's teach mode; see processes/README.md)
oMh: {t: [0.0001344362671, -0.0002593306458, 0.07037144729], thetau: [0.003083610756, 0.002708261621, 0.0004921672578]}  # desired hand pose in the object frame (m, rad)
cMdBox: {t: [0.0003426107643, -0.01350051525, 0.3717989882], thetau: [0.862866723, -2.604367145, 0.991801447]}  # desired object pose in the camera at the head angles below
head: {HeadYaw: -0.5900097597, HeadPitch: 0.1404325323}
arm: [0.3907743989, -0.618186771, 0.3383621552, 0.9694611711, -0.1983385246]  # arm joints at the teach (reported)
symmetry_order: 0
taught: "teach mode, image utime 10804166"
