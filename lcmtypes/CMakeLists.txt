# Generates C++ headers and a Java jar from every lcmtypes/vsgrasp_*.lcm with
# lcm-gen; both regenerate when a .lcm file changes.
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java 11 REQUIRED COMPONENTS Development)
execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --variable=classpath lcm-java
                OUTPUT_VARIABLE LCM_JAR OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _lcm_java_rc)
if(NOT _lcm_java_rc EQUAL 0 OR NOT EXISTS "${LCM_JAR}")
  message(FATAL_ERROR "lcm.jar not found through 'pkg-config --variable=classpath lcm-java' (install liblcm-java)")
endif()
set(LCM_JAR ${LCM_JAR} CACHE INTERNAL "lcm.jar")

file(GLOB VSGRASP_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vsgrasp_*.lcm)
list(SORT VSGRASP_LCM_FILES)

set(_cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(_java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
set(_cpp_out "")
set(_java_out "")
foreach(_lcm ${VSGRASP_LCM_FILES})
  get_filename_component(_name ${_lcm} NAME_WE)      # vsgrasp_image_t
  string(REGEX REPLACE "^vsgrasp_" "" _type ${_name}) # image_t
  list(APPEND _cpp_out ${_cpp_dir}/vsgrasp/${_type}.hpp)
  list(APPEND _java_out ${_java_dir}/vsgrasp/${_type}.java)
endforeach()

add_custom_command(
  OUTPUT ${_cpp_out}
  COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${_cpp_dir} ${VSGRASP_LCM_FILES}
  DEPENDS ${VSGRASP_LCM_FILES}
  COMMENT "lcm-gen C++ types"
  VERBATIM)
add_custom_command(
  OUTPUT ${_java_out}
  COMMAND ${LCM_GEN} --java --jpath ${_java_dir} ${VSGRASP_LCM_FILES}
  DEPENDS ${VSGRASP_LCM_FILES}
  COMMENT "lcm-gen Java types"
  VERBATIM)
add_custom_target(vsgrasp_lcmtypes_cpp DEPENDS ${_cpp_out})

add_library(vsgrasp_lcmtypes INTERFACE)
target_include_directories(vsgrasp_lcmtypes INTERFACE ${_cpp_dir})
target_link_libraries(vsgrasp_lcmtypes INTERFACE PkgConfig::LCM)
add_dependencies(vsgrasp_lcmtypes vsgrasp_lcmtypes_cpp)

set(VSGRASP_JAR ${CMAKE_CURRENT_BINARY_DIR}/vsgrasp_lcmtypes.jar)
set(VSGRASP_JAR ${VSGRASP_JAR} CACHE INTERNAL "vsgrasp LCM types jar")
set(_classes ${CMAKE_CURRENT_BINARY_DIR}/classes)
add_custom_command(
  OUTPUT ${VSGRASP_JAR}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_classes}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_classes}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -source 8 -target 8 -Xlint:-options
          -cp ${LCM_JAR} -d ${_classes} ${_java_out}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${VSGRASP_JAR} -C ${_classes} .
  DEPENDS ${_java_out}
  COMMENT "javac + jar: vsgrasp_lcmtypes.jar"
  VERBATIM)
add_custom_target(vsgrasp_lcmtypes_jar ALL DEPENDS ${VSGRASP_JAR})
