# The libraries every process picks from: each links only what its headers
# and sources need, and each has an include prefix of its own (README.md).
add_subdirectory(base)            # vsgrasp/base/: log, shutdown, clock, data paths (no LCM, ViSP, OpenCV)
add_subdirectory(report)          # vsgrasp/report/: the figures of benchmarks and campaigns, their JSON
add_subdirectory(process)         # vsgrasp/process/: child processes, shell quoting
add_subdirectory(checked_decode)  # vsgrasp/checked_decode/: the checked decode of every LCM type
add_subdirectory(lcm)             # vsgrasp/lcm/: LcmNode, handle_until, the processes' command line
add_subdirectory(files)           # vsgrasp/files/: config tree (YAML/XML), .cao, hand plate layout
add_subdirectory(vision)          # vsgrasp/vision/: messages <-> ViSP / OpenCV / Eigen, camera models, calibration files
add_subdirectory(image_loop)      # vsgrasp/image_loop/: the trackers' newest-image loop
add_subdirectory(robot_model)     # vsgrasp/robot_model/: URDF kinematics and IK (the servo's and the simulator's)
