stale_bound: 0.3
base_gain: [0.6, 0.07, 3]
carry_hand: [0.1, -0.3, 0.9]
mode: open-loop
latch_object: off
