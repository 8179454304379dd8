# A ROS 2 camera under Eclipse Cyclone DDS (what a robot running rmw_cyclonedds_cpp publishes) feeding
# the real vpr-extractor, which runs Fast DDS: vendor interoperation over UDP loopback. Cyclone is a
# test-only dependency (Debian cyclonedds-dev + cyclonedds-tools for idlc); without it these tests are
# not built.
find_package(CycloneDDS CONFIG QUIET)
# idlc is in cyclonedds-tools, only recommended by cyclonedds-dev (absent after --no-install-recommends).
find_program(VPR_CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT VPR_CYCLONE_IDLC)
  message(STATUS "Cyclone DDS or its idlc not found (Debian: cyclonedds-dev cyclonedds-tools): "
                 "tests/extractor/cyclone (Cyclone camera -> vpr-extractor interop test) not built")
  return()
endif()
enable_language(C)  # idlc writes C

# ROS 2's wire types (sensor_msgs::msg::dds_::Image_ ...) compiled by idlc into ros2_image.{c,h}.
# The generated C is compiled here, without the project's C++ warning flags (the INTERFACE library
# idlc_generate makes would add ros2_image.c to every consumer).
idlc_generate(TARGET vpr_cyclone_ros2_idl FILES ros2_image.idl)
add_library(vpr_cyclone_ros2_types STATIC ${CMAKE_CURRENT_BINARY_DIR}/ros2_image.c)
add_dependencies(vpr_cyclone_ros2_types vpr_cyclone_ros2_idl_generate)
target_include_directories(vpr_cyclone_ros2_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(vpr_cyclone_ros2_types PUBLIC CycloneDDS::ddsc)

add_executable(vpr_cyclone_camera vpr_cyclone_camera.cc)
target_include_directories(vpr_cyclone_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# vpr_common: the command line (util/command_line.h); no DDS in it.
target_link_libraries(vpr_cyclone_camera PRIVATE vpr_cyclone_ros2_types vpr_common ${OpenCV_LIBS} vpr_warnings)

vpr_add_gtest(extractor_cyclone_camera_test cyclone_camera_test.cc LIBS vpr_extractor)
target_include_directories(extractor_cyclone_camera_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/extractor
                                                                  ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(extractor_cyclone_camera_test PRIVATE
  VPR_EXTRACTOR_EXE="$<TARGET_FILE:vpr-extractor>"
  VPR_CYCLONE_CAMERA_EXE="$<TARGET_FILE:vpr_cyclone_camera>"
  VPR_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-loopback.xml")
add_dependencies(extractor_cyclone_camera_test vpr-extractor vpr_cyclone_camera)
