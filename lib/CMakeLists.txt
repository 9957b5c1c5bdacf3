configure_file(tec/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tec/core/version.hpp @ONLY)

# tec_core: the parts without third-party dependencies beyond Eigen (also what the fuzzers link).
add_library(tec_core STATIC
  tec/core/error.cpp
  tec/core/strings.cpp
  tec/core/paths.cpp
  tec/core/pool.cpp
  tec/core/limits.cpp
  tec/io/ply.cpp
  tec/io/bytes.cpp
  tec/io/cloud.cpp
)
target_include_directories(tec_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The shipped data relative to an installed executable, whatever the prefix, and the source
# tree's for tools run from the build tree (lib/tec/core/paths).
file(RELATIVE_PATH tec_bin_to_data /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_DATADIR}/tec)
set_source_files_properties(tec/core/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEC_BIN_TO_DATA=\"${tec_bin_to_data}\";TEC_SOURCE_DATA=\"${PROJECT_SOURCE_DIR}/share/tec\"")
target_link_libraries(tec_core PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json PRIVATE tec_warnings)
set_target_properties(tec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)  # also linked into tec-pcd.so

add_library(tec STATIC
  tec/io/text.cpp
  tec/io/mesh.cpp
  tec/io/h5.cpp
  tec/io/h5_probe.cpp
  tec/io/contain.cpp
  tec/io/cloud_h5.cpp
  tec/io/atomic.cpp
  tec/io/temp_file.cpp
  tec/io/format.cpp
  tec/io/cloud_io.cpp
  tec/geometry/kdtree.cpp
  tec/geometry/order.cpp
  tec/geometry/filters.cpp
  tec/synth/synth.cpp
  tec/synth/synth_tool.cpp
  tec/info/info.cpp
  tec/info/info_tool.cpp
  tec/diff/diff.cpp
  tec/diff/diff_tool.cpp
  tec/laplace/fans.cpp
  tec/laplace/tufted.cpp
  tec/laplace/laplace.cpp
  tec/laplace/laplace_h5.cpp
  tec/laplace/laplace_tool.cpp
  tec/spectral/blas.cpp
  tec/spectral/cholmod.cpp
  tec/spectral/eigs.cpp
  tec/spectral/lanczos.cpp
  tec/target/target.cpp
  tec/target/target_h5.cpp
  tec/target/build.cpp
  tec/target/target_tool.cpp
  tec/coverage/cga.cpp
  tec/coverage/poly.cpp
  tec/coverage/field.cpp
  tec/coverage/smc.cpp
  tec/coverage/cover.cpp
  tec/coverage/cover_h5.cpp
  tec/coverage/steer.cpp
  tec/coverage/cover_tool.cpp
  tec/eval/run.cpp
  tec/eval/metrics.cpp
  tec/eval/aggregate.cpp
  tec/eval/plot.cpp
  tec/eval/track.cpp
  tec/eval/collect.cpp
  tec/eval/collect_tool.cpp
  tec/eval/table.cpp
  tec/eval/eval_tool.cpp
  tec/view/view.cpp
  tec/view/view_tool.cpp
  tec/cga/cga.cpp
  tec/robot/robot.cpp
  tec/robot/controller.cpp
  tec/robot/replay.cpp
  tec/robot/simulate.cpp
  tec/robot/track_tool.cpp
  tec/io/derive.cpp
  tec/io/convert.cpp
  tec/spectral/eigs_h5.cpp
  tec/spectral/eigs_tool.cpp
  tec/cli/tool.cpp
  tec/cli/progress.cpp
  tec/cli/units.cpp

)
# PCD: the module that links PCL, loaded by tec/io/pcd.cpp on first use (build tree:
# build/lib/tec/tec-pcd.so; installed: <libdir>/tec/tec-pcd.so, found relative to the tools).
target_sources(tec PRIVATE tec/io/pcd.cpp)
target_link_libraries(tec PUBLIC ${CMAKE_DL_LIBS})
file(RELATIVE_PATH tec_bin_to_plugins /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_LIBDIR}/tec)
set_source_files_properties(tec/io/pcd.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEC_BIN_TO_PLUGINS=\"${tec_bin_to_plugins}\";TEC_BUILD_PLUGINS=\"${PROJECT_BINARY_DIR}/lib/tec\"")
if(TEC_WITH_PCL)
  target_compile_definitions(tec PRIVATE TEC_WITH_PCL=1)
  add_library(tec_pcd MODULE tec/io/pcd_module.cpp)
  set_target_properties(tec_pcd PROPERTIES PREFIX "" OUTPUT_NAME tec-pcd CXX_VISIBILITY_PRESET hidden
                                           LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/tec)
  target_include_directories(tec_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(tec_pcd PRIVATE tec_core tec_pcl tec_warnings)
  install(TARGETS tec_pcd LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tec)
  # Tools that read PCD need the module built beside them.
  add_dependencies(tec tec_pcd)
endif()
target_link_libraries(tec
  PUBLIC tec_core nlohmann_json::nlohmann_json CLI11::CLI11 OpenMP::OpenMP_CXX Threads::Threads
         tec_hdf5 tec_cholmod
  PRIVATE tec_warnings assimp::assimp tec_stb PkgConfig::CAIRO tec_urdfdom tec_kdl)
target_link_libraries(tec PUBLIC nanoflann::nanoflann)
add_library(tec::tec ALIAS tec)

# ROS 1 bags (tec-bag) through Debian's ROS libraries (librosbag-storage-dev, libsensor-msgs-dev,
# libgeometry-msgs-dev). Their CMake configs run catkin's templates with a Python that has
# catkin_pkg: Debian's, not a pyenv shim.
set(TEC_WITH_ROS AUTO CACHE STRING "Build tec-bag (ROS 1 bags): AUTO (when Debian's ROS libraries are found), ON (required), OFF")
set_property(CACHE TEC_WITH_ROS PROPERTY STRINGS AUTO ON OFF)
if(NOT TEC_WITH_ROS STREQUAL "OFF")
  if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(rosbag_storage QUIET)
  find_package(sensor_msgs QUIET)
  find_package(geometry_msgs QUIET)
  if(rosbag_storage_FOUND AND sensor_msgs_FOUND AND geometry_msgs_FOUND)
    # ROS 2 bags: tec's reader of rosbag2's MCAP and sqlite3 storage (Debian has no ROS 2).
    pkg_check_modules(TEC_ROS2_STORAGE REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
    add_library(tec_bag STATIC tec/bag/bag.cpp tec/bag/ros2.cpp tec/bag/bag_tool.cpp)
    target_include_directories(tec_bag SYSTEM PUBLIC ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
                               ${geometry_msgs_INCLUDE_DIRS})
    target_link_libraries(tec_bag PUBLIC tec ${rosbag_storage_LIBRARIES} rostime cpp_common roscpp_serialization console_bridge
                          PRIVATE tec_warnings PkgConfig::TEC_ROS2_STORAGE)
  elseif(TEC_WITH_ROS STREQUAL "ON")
    message(FATAL_ERROR "TEC_WITH_ROS=ON but the ROS bag libraries were not found (scripts/install-deps.sh installs them)")
  else()
    message(WARNING "ROS bag libraries not found: tec-bag is not built (scripts/install-deps.sh installs them)")
  endif()
endif()
