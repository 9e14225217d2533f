# vsgrasp-procman: a bot-procman compatible process manager (sheriff + deputy).
#
# The libbot2 procman LCM types (package bot_procman) are generated here with
# lcm-gen, separately from the project's vsgrasp types.
set(_pm_lcm_dir ${CMAKE_CURRENT_SOURCE_DIR}/lcmtypes)
set(_pm_types command2_t sheriff_cmd2_t deputy_cmd2_t orders2_t info2_t printf_t discovery_t)
set(_pm_lcm_files "")
set(_pm_cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/cpp)
set(_pm_java_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/java)
set(_pm_cpp_out "")
set(_pm_java_out "")
foreach(_t ${_pm_types})
  list(APPEND _pm_lcm_files ${_pm_lcm_dir}/bot_procman_${_t}.lcm)
  list(APPEND _pm_cpp_out ${_pm_cpp_dir}/bot_procman/${_t}.hpp)
  list(APPEND _pm_java_out ${_pm_java_dir}/bot_procman/${_t}.java)
endforeach()

add_custom_command(
  OUTPUT ${_pm_cpp_out}
  COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${_pm_cpp_dir} ${_pm_lcm_files}
  DEPENDS ${_pm_lcm_files}
  COMMENT "lcm-gen C++ bot_procman types"
  VERBATIM)
add_custom_target(bot_procman_lcmtypes_cpp DEPENDS ${_pm_cpp_out})
add_library(bot_procman_lcmtypes INTERFACE)
target_include_directories(bot_procman_lcmtypes INTERFACE ${_pm_cpp_dir})
target_link_libraries(bot_procman_lcmtypes INTERFACE PkgConfig::LCM)
add_dependencies(bot_procman_lcmtypes bot_procman_lcmtypes_cpp)

# A small separate jar so that lcm-spy decodes the PMD_* channels.
set(BOT_PROCMAN_JAR ${CMAKE_CURRENT_BINARY_DIR}/bot_procman_lcmtypes.jar)
set(BOT_PROCMAN_JAR ${BOT_PROCMAN_JAR} CACHE INTERNAL "bot_procman LCM types jar")
set(_pm_classes ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/classes)
add_custom_command(
  OUTPUT ${_pm_java_out}
  COMMAND ${LCM_GEN} --java --jpath ${_pm_java_dir} ${_pm_lcm_files}
  DEPENDS ${_pm_lcm_files}
  COMMENT "lcm-gen Java bot_procman types"
  VERBATIM)
add_custom_command(
  OUTPUT ${BOT_PROCMAN_JAR}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_pm_classes}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_pm_classes}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -source 8 -target 8 -Xlint:-options
          -cp ${LCM_JAR} -d ${_pm_classes} ${_pm_java_out}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${BOT_PROCMAN_JAR} -C ${_pm_classes} .
  DEPENDS ${_pm_java_out}
  COMMENT "javac + jar: bot_procman_lcmtypes.jar"
  VERBATIM)
add_custom_target(bot_procman_lcmtypes_jar ALL DEPENDS ${BOT_PROCMAN_JAR})

# Plain logic, one concept per file; main.cpp only wires it to the command line.
add_library(vsgrasp_procman
  src/config.cpp
  src/exec_split.cpp
  src/proc_stats.cpp
  src/process_table.cpp
  src/deputy.cpp
  src/sheriff.cpp
  src/script_runner.cpp
  src/status_table.cpp
  src/event_loop.cpp)
target_include_directories(vsgrasp_procman PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_procman PUBLIC bot_procman_lcmtypes vsgrasp_common PRIVATE util)

add_executable(vsgrasp-procman src/main.cpp)
target_link_libraries(vsgrasp-procman PRIVATE vsgrasp_procman CLI11::CLI11)
