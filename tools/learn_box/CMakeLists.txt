find_package(nlohmann_json 3 REQUIRED)
add_executable(vsgrasp-learn-box main.cpp check.cpp)
target_link_libraries(vsgrasp-learn-box PRIVATE vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision vsgrasp_base CLI11::CLI11
  nlohmann_json::nlohmann_json)

# The box's keypoint learning data, made by the build rather than kept in git
# (about 10 s, one core; headless: the renderer is EGL surfaceless). Made again
# when the tool (the learning code, the renderer) or a model file it reads changes.
set(_models ${CMAKE_SOURCE_DIR}/models)
set(_learn_env)
if(VSGRASP_SANITIZE OR VSGRASP_FUZZ)
  # A data step, not a test: LeakSanitizer's exit check crashes in this program
  # (scanning the GL driver's thread-local storage), so leaks are not checked here.
  set(_learn_env ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0)
endif()
add_custom_command(OUTPUT ${VSGRASP_BOX_KEYPOINTS}
  COMMAND ${_learn_env} $<TARGET_FILE:vsgrasp-learn-box> --models ${_models} --out ${VSGRASP_BOX_KEYPOINTS}
  DEPENDS vsgrasp-learn-box ${_models}/box.cao ${_models}/box.xml ${_models}/box_texture.png ${_models}/pepper.urdf
    ${_models}/hand_plate.yaml
  COMMENT "Learning the box keypoints (vsgrasp-learn-box)"
  VERBATIM)
add_custom_target(vsgrasp_box_keypoints ALL DEPENDS ${VSGRASP_BOX_KEYPOINTS})
