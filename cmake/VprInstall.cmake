# Installing vpr (docs/deployment.md, "Installed layout"): the programs, the data they ship with, the
# systemd units and the docs in GNUInstallDirs places, and the exported CMake package (vpr::core,
# vpr::client) with a pkg-config file. Included once from the top-level CMakeLists.txt after every
# target exists; it names targets, so the folders that define them need no install code.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VPR_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/vpr)
set(VPR_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/vpr)
set(VPR_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vpr)
set(VPR_INSTALL_UNIT_DIR lib/systemd/system CACHE STRING "systemd unit folder, relative to the install prefix")
if(IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  message(FATAL_ERROR "CMAKE_INSTALL_DATADIR must be relative to the prefix (got ${CMAKE_INSTALL_DATADIR}): "
                      "the programs find their data relative to their own install prefix")
endif()

# --- Finding the data (common/util/data_dir.h) --------------------------------------------------
# Compiled in relative to the prefix (and, for library users, the configured prefix), never as a
# path of the source or build tree. The build tree gets the same
# layout as links into the source's deploy/, so programs run from the build tree find it too.
set_source_files_properties(${PROJECT_SOURCE_DIR}/common/util/data_dir.cc TARGET_DIRECTORY vpr_common
  PROPERTIES COMPILE_DEFINITIONS
    "VPR_INSTALL_DATA_SUBDIR=\"${VPR_INSTALL_DATA_DIR}\";VPR_INSTALL_FULL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/vpr\"")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${VPR_INSTALL_DATA_DIR})
foreach(data dds models)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/deploy/${data} ${PROJECT_BINARY_DIR}/${VPR_INSTALL_DATA_DIR}/${data} SYMBOLIC)
endforeach()

# --- What the binaries report (common/util/build_info.h) ----------------------------------------
if(VPR_NATIVE_ARCH)
  set(vpr_native 1)
else()
  set(vpr_native 0)
endif()
set_source_files_properties(${PROJECT_SOURCE_DIR}/common/util/build_info.cc TARGET_DIRECTORY vpr_common
  PROPERTIES COMPILE_DEFINITIONS
    "VPR_VERSION=\"${PROJECT_VERSION}\";VPR_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";VPR_NATIVE_ARCH=${vpr_native}")

# --- Programs, data, units, docs (component "runtime": the vpr .deb) ----------------------------
install(TARGETS vpr vpr-matcher vpr-extractor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
file(GLOB vpr_dds_profiles ${PROJECT_SOURCE_DIR}/deploy/dds/*.xml)
file(GLOB vpr_model_specs ${PROJECT_SOURCE_DIR}/deploy/models/*.model)
install(FILES ${vpr_dds_profiles} DESTINATION ${VPR_INSTALL_DATA_DIR}/dds COMPONENT runtime)
install(FILES ${vpr_model_specs} DESTINATION ${VPR_INSTALL_DATA_DIR}/models COMPONENT runtime)
# Example settings for the units' --config /etc/vpr/*.toml (docs/deployment.md, "Config files").
file(GLOB vpr_configs ${PROJECT_SOURCE_DIR}/deploy/config/*.toml)
install(FILES ${vpr_configs} DESTINATION ${VPR_INSTALL_DATA_DIR}/config COMPONENT runtime)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/security/make_credentials.sh
        DESTINATION ${VPR_INSTALL_DATA_DIR}/security COMPONENT runtime)
file(GLOB vpr_docs ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${vpr_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
# The units name the programs by absolute path: written at install time, for the prefix installed
# to (cmake --install --prefix, or /usr when CPack builds the .deb).
file(GLOB vpr_units ${PROJECT_SOURCE_DIR}/deploy/systemd/*.service)
install(CODE "set(VPR_UNITS \"${vpr_units}\")
set(VPR_UNIT_DIR \"${VPR_INSTALL_UNIT_DIR}\")
set(VPR_BIN_DIR \"${CMAKE_INSTALL_BINDIR}\")" COMPONENT runtime)
install(SCRIPT ${CMAKE_CURRENT_LIST_DIR}/VprInstallUnits.cmake COMPONENT runtime)

# --- The CMake package and pkg-config file (component "dev": the libvpr-dev .deb) ---------------
# The include folders of a target that lie under FROM become $<BUILD_INTERFACE:...> here and
# $<INSTALL_INTERFACE:TO/...> once installed (an exported target must not name the source tree).
function(vpr_export_includes target from to)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(mapped)
  foreach(dir ${dirs})
    string(FIND "${dir}" "${from}" at)
    if(at EQUAL 0)
      file(RELATIVE_PATH rel ${from} ${dir})
      list(APPEND mapped "$<BUILD_INTERFACE:${dir}>" "$<INSTALL_INTERFACE:${to}/${rel}>")
    else()
      list(APPEND mapped "${dir}")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mapped}")
  get_target_property(system_dirs ${target} INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  if(system_dirs)
    set(mapped_system)
    foreach(dir ${system_dirs})
      string(FIND "${dir}" "${from}" at)
      if(at EQUAL 0)
        file(RELATIVE_PATH rel ${from} ${dir})
        list(APPEND mapped_system "$<BUILD_INTERFACE:${dir}>" "$<INSTALL_INTERFACE:${to}/${rel}>")
      else()
        list(APPEND mapped_system "${dir}")
      endif()
    endforeach()
    set_target_properties(${target} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${mapped_system}")
  endif()
endfunction()

set(vpr_msgs_gen ${PROJECT_BINARY_DIR}/idl/gen)
vpr_export_includes(vpr_common ${PROJECT_SOURCE_DIR}/common ${VPR_INSTALL_INCLUDE_DIR})
vpr_export_includes(vpr_idl ${PROJECT_SOURCE_DIR}/idl ${VPR_INSTALL_INCLUDE_DIR})
vpr_export_includes(vpr_idl_types ${vpr_msgs_gen} ${VPR_INSTALL_INCLUDE_DIR}/msgs)
vpr_export_includes(vpr_matcher_client ${PROJECT_SOURCE_DIR}/matcher/client ${VPR_INSTALL_INCLUDE_DIR}/client)
# <vpr/client/matcher_client.h> works as well as "matcher_client.h".
target_include_directories(vpr_matcher_client INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# vpr::core = the algorithm library (common/), vpr::client = the matcher's client library; vpr::dds
# and vpr::msgs are what the client needs (idl/); vpr::internal_warnings is only the project's
# warning flags, link-only (a static library's private dependency must be exported too).
set_target_properties(vpr_common PROPERTIES EXPORT_NAME core)
set_target_properties(vpr_matcher_client PROPERTIES EXPORT_NAME client)
set_target_properties(vpr_idl PROPERTIES EXPORT_NAME dds)
set_target_properties(vpr_idl_types PROPERTIES EXPORT_NAME msgs)
set_target_properties(vpr_warnings PROPERTIES EXPORT_NAME internal_warnings)
install(TARGETS vpr_common vpr_idl vpr_idl_types vpr_matcher_client vpr_warnings EXPORT vprTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT vprTargets NAMESPACE vpr:: DESTINATION ${VPR_INSTALL_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/vprConfig.cmake.in ${PROJECT_BINARY_DIR}/vprConfig.cmake
  INSTALL_DESTINATION ${VPR_INSTALL_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vprConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vprConfig.cmake ${PROJECT_BINARY_DIR}/vprConfigVersion.cmake
        DESTINATION ${VPR_INSTALL_CMAKE_DIR} COMPONENT dev)

# Public headers, in the folders the code includes them from: "util/check.h" (common/),
# "dds/participant.h" (idl/), "Answer.h" and "vpr_msgs/msg/Answer.h" (generated), "matcher_client.h".
install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/ DESTINATION ${VPR_INSTALL_INCLUDE_DIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "metrics" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/dds DESTINATION ${VPR_INSTALL_INCLUDE_DIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${vpr_msgs_gen}/ DESTINATION ${VPR_INSTALL_INCLUDE_DIR}/msgs COMPONENT dev
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/matcher/client/ DESTINATION ${VPR_INSTALL_INCLUDE_DIR}/client COMPONENT dev
        FILES_MATCHING PATTERN "*.h")

# pkg-config: the same include folders, and every library (the vpr ones are static) in link order.
get_target_property(vpr_msgs_dirs vpr_idl_types INTERFACE_INCLUDE_DIRECTORIES)
set(VPR_PC_CFLAGS "-I\${includedir} -I\${includedir}/vpr -I\${includedir}/vpr/client")
string(REGEX MATCHALL "\\$<INSTALL_INTERFACE:[^>]*>" vpr_msgs_install "${vpr_msgs_dirs}")
list(REMOVE_DUPLICATES vpr_msgs_install)
foreach(entry ${vpr_msgs_install})
  string(REGEX REPLACE "^\\$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/?(.*)>$" "\\1" rel "${entry}")
  string(REGEX REPLACE "/$" "" rel "${rel}")
  string(APPEND VPR_PC_CFLAGS " -I\${includedir}/${rel}")
endforeach()
file(RELATIVE_PATH VPR_PC_UP /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${CMAKE_CURRENT_LIST_DIR}/vpr.pc.in ${PROJECT_BINARY_DIR}/vpr.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/vpr.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
