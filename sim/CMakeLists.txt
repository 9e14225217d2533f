add_subdirectory(scenario)  # vsgrasp/sim_scenario/: the scenario and its SIM_CONTROL message (no Bullet)
add_subdirectory(physics)   # vsgrasp/sim_physics/: Bullet
add_subdirectory(render)    # vsgrasp/sim_render/: EGL / OpenGL, textures, camera effects (no Bullet)
add_subdirectory(app)       # vsgrasp/sim_app/: the Simulator, the camera's view of the lab, vsgrasp-sim
