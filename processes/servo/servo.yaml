# vsgrasp-servo settings: every key is optional (the defaults are in
# processes/servo/include/vsgrasp/servo/servo_config.hpp and listed in
# processes/README.md). Gains: [l0, linf, l0'] of vpAdaptiveGain.
mode: pbvs
base_gain: [1.5, 0.4, 3.0]      # fast from afar (processes/README.md); the reference code's: [0.6, 0.07, 3.0]
# m/s (Pepper's default). The knocked boxes it caused were the arm's: the base stopped before the
# arm reached the carry posture and ARM_PREPARE's rise swept the fingers into the box from 15 cm
# low; ARM_PREPARE now finishes the carry posture first. Lab, seeds 11-110 in chunks of 25,
# vsgrasp-trials --trials 25 --jobs 2 --seed S --mode pbvs: 99 of 100, median time to grasp 8.1 s.
base_max_linear: 0.35
arm_gain: [3.0, 1.0, 30.0]      # from the loop's latency (processes/README.md); the reference code's: [0.6, 0.1, 3.0]
stale_bound: 0.2                 # s
hold_timeout: 10.0               # s
arm_tolerance_translation: 0.001 # m
arm_tolerance_rotation: 0.0175   # rad
