configure_file(tec/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tec/core/version.hpp @ONLY)

# The library as floors (docs/architecture.md): one static library per folder of lib/tec, each
# linking only the floors below it. cmake/check_floors.cmake, run at configure time and as the
# ctest lint.floors, fails when a file includes a header of a floor its target does not link,
# so an import that runs back up the floors does not build.
#
# tec_floor(NAME [DIR folder] SOURCES ... [FLOORS lower floors] [PUBLIC libs] [PRIVATE libs])
# makes tec_NAME (tec::NAME when installed). DIR: the folder its files are in (default NAME);
# a folder may hold more than one floor target (io: io_base and io).
function(tec_floor name)
  cmake_parse_arguments(F "" "DIR" "SOURCES;FLOORS;PUBLIC;PRIVATE" ${ARGN})
  if(NOT F_DIR)
    set(F_DIR ${name})
  endif()
  set(floors)
  foreach(f IN LISTS F_FLOORS)
    list(APPEND floors tec_${f})
  endforeach()
  add_library(tec_${name} STATIC ${F_SOURCES})
  target_link_libraries(tec_${name} PUBLIC ${floors} ${F_PUBLIC} PRIVATE tec_warnings ${F_PRIVATE})
  set_target_properties(tec_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(tec::${name} ALIAS tec_${name})
  set_property(GLOBAL APPEND PROPERTY TEC_FLOORS ${name})
  set_property(GLOBAL PROPERTY TEC_FLOOR_${name}_DIR ${F_DIR})
  set_property(GLOBAL PROPERTY TEC_FLOOR_${name}_SOURCES ${F_SOURCES})
  set_property(GLOBAL PROPERTY TEC_FLOOR_${name}_FLOORS ${F_FLOORS})
endfunction()

# core: errors, strings, paths, the thread pool, limits; nothing beyond Eigen and JSON.
tec_floor(core SOURCES tec/core/error.cpp tec/core/strings.cpp tec/core/paths.cpp tec/core/pool.cpp tec/core/limits.cpp tec/core/lengths.cpp
          PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json)
target_include_directories(tec_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The shipped data relative to an installed executable, whatever the prefix, and the source
# tree's for tools run from the build tree (lib/tec/core/paths).
file(RELATIVE_PATH tec_bin_to_data /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_DATADIR}/tec)
set_source_files_properties(tec/core/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEC_BIN_TO_DATA=\"${tec_bin_to_data}\";TEC_SOURCE_DATA=\"${PROJECT_SOURCE_DIR}/share/tec\"")

# io_base: the cloud type, bytes and PLY, without third-party libraries: what the PLY fuzzer
# and the PCD module link.
tec_floor(io_base DIR io SOURCES tec/io/ply.cpp tec/io/bytes.cpp tec/io/cloud.cpp FLOORS core)
set_target_properties(tec_core tec_io_base PROPERTIES POSITION_INDEPENDENT_CODE ON)  # also in the modules

# io: every file format (HDF5, text, meshes and PCD through their modules), atomic
# outputs, the contained first read of untrusted files.
tec_floor(io SOURCES tec/io/text.cpp tec/io/mesh.cpp tec/io/h5.cpp tec/io/h5_probe.cpp tec/io/contain.cpp
          tec/io/cloud_h5.cpp tec/io/atomic.cpp tec/io/temp_file.cpp tec/io/format.cpp tec/io/cloud_io.cpp
          tec/io/derive.cpp tec/io/carry.cpp tec/io/pcd.cpp tec/io/plugin.cpp
          FLOORS io_base core PUBLIC tec_hdf5 ${CMAKE_DL_LIBS})
# The modules the tools load on first use (tec/io/plugin.cpp; build tree: build/lib/tec/;
# installed: <libdir>/tec/, found relative to the tools): PCL's for PCD, assimp's for meshes.
file(RELATIVE_PATH tec_bin_to_plugins /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_LIBDIR}/tec)
set_source_files_properties(tec/io/plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "TEC_BIN_TO_PLUGINS=\"${tec_bin_to_plugins}\";TEC_BUILD_PLUGINS=\"${PROJECT_BINARY_DIR}/lib/tec\"")
add_library(tec_mesh MODULE tec/io/mesh_module.cpp)
set_target_properties(tec_mesh PROPERTIES PREFIX "" OUTPUT_NAME tec-mesh CXX_VISIBILITY_PRESET hidden
                                          LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/tec)
target_link_libraries(tec_mesh PRIVATE tec_io_base assimp::assimp tec_warnings)
install(TARGETS tec_mesh LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tec)
add_dependencies(tec_io tec_mesh)  # tools that read meshes need it built beside them
if(TEC_WITH_PCL)
  target_compile_definitions(tec_io PRIVATE TEC_WITH_PCL=1)
  add_library(tec_pcd MODULE tec/io/pcd_module.cpp)
  set_target_properties(tec_pcd PROPERTIES PREFIX "" OUTPUT_NAME tec-pcd CXX_VISIBILITY_PRESET hidden
                                           LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/tec)
  target_include_directories(tec_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(tec_pcd PRIVATE tec_io_base tec_pcl tec_warnings)
  install(TARGETS tec_pcd LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tec)
  # Tools that read PCD need the module built beside them.
  add_dependencies(tec_io tec_pcd)
endif()

# geometry: k-d trees (nanoflann), point orders, cloud filters.
tec_floor(geometry SOURCES tec/geometry/kdtree.cpp tec/geometry/order.cpp tec/geometry/filters.cpp tec/geometry/pieces.cpp
          tec/geometry/sample_faces.cpp tec/geometry/normals.cpp
          FLOORS io PUBLIC nanoflann::nanoflann OpenMP::OpenMP_CXX)
# cga: conformal geometric algebra (motors, lines, spheres) for the contact controller.
tec_floor(cga SOURCES tec/cga/cga.cpp FLOORS core)
# laplace: the robust Laplacian of a point cloud or mesh (Sharp & Crane 2020).
tec_floor(laplace SOURCES tec/laplace/fans.cpp tec/laplace/tufted.cpp tec/laplace/laplace.cpp tec/laplace/laplace_h5.cpp
          FLOORS geometry io)
# spectral: the generalized eigenpairs C φ = λ M φ (shift-invert Lanczos over CHOLMOD).
tec_floor(spectral SOURCES tec/spectral/blas.cpp tec/spectral/cholmod.cpp tec/spectral/eigs.cpp tec/spectral/lanczos.cpp tec/spectral/block_krylov.cpp
          tec/spectral/eigs_h5.cpp
          FLOORS io PUBLIC tec_cholmod OpenMP::OpenMP_CXX)
# geodesic: distances on clouds and meshes by the heat method, on the robust Laplacian.
tec_floor(geodesic SOURCES tec/geodesic/heat.cpp FLOORS spectral laplace geometry io)
# synth: surfaces with known geometry, captured as a camera would.
tec_floor(synth SOURCES tec/synth/synth.cpp tec/synth/solids.cpp FLOORS geometry io)
# target: the coverage target p from colour, data, masks, disks; the closed loop.
tec_floor(target SOURCES tec/target/target.cpp tec/target/target_h5.cpp tec/target/build.cpp
          FLOORS geodesic laplace spectral geometry io PRIVATE tec_stb)
# coverage: the paper's coverage loop and its controllers.
tec_floor(coverage SOURCES tec/coverage/tangent_sphere.cpp tec/coverage/poly.cpp tec/coverage/field.cpp
          tec/coverage/smc.cpp tec/coverage/cover.cpp tec/coverage/cover_h5.cpp tec/coverage/steer.cpp tec/coverage/transit.cpp
          FLOORS target spectral laplace geometry io)
# robot: URDF arms, the CGA contact controller, replay and simulation.
tec_floor(robot SOURCES tec/robot/robot.cpp tec/robot/controller.cpp tec/robot/replay.cpp tec/robot/simulate.cpp tec/robot/reach.cpp tec/robot/plan.cpp
          FLOORS cga coverage target geometry io PRIVATE tec_urdfdom tec_kdl)
# eval: metrics of runs recomputed from their trajectories (and of what an arm's log achieved),
# statistics, tables, summaries.
tec_floor(eval SOURCES tec/eval/run.cpp tec/eval/metrics.cpp tec/eval/aggregate.cpp tec/eval/track.cpp
          tec/eval/achieved.cpp tec/eval/collect.cpp tec/eval/table.cpp
          FLOORS robot coverage target geometry io)
# plot: figures with Cairo (the toolkit, and each figure beside it).
tec_floor(plot SOURCES tec/plot/style.cpp tec/plot/canvas.cpp tec/plot/text.cpp tec/plot/ticks.cpp tec/plot/series.cpp
          tec/plot/frame.cpp tec/plot/legend.cpp tec/plot/metric_figure.cpp tec/plot/box_figure.cpp
          tec/plot/render_figure.cpp tec/plot/xy_figure.cpp
          FLOORS eval target geometry io PRIVATE PkgConfig::CAIRO)
# view: tec-view's self-contained HTML page.
tec_floor(view SOURCES tec/view/view.cpp FLOORS eval laplace geometry io)
# info and diff: what a file holds; a file against its golden one.
tec_floor(info SOURCES tec/info/info.cpp FLOORS laplace geometry io)
tec_floor(diff SOURCES tec/diff/diff.cpp FLOORS io)
# commands: each tool's work as one run_*_command over a RunContext, no command line.
tec_floor(commands SOURCES tec/commands/context.cpp tec/commands/progress.cpp tec/commands/units.cpp
          tec/commands/synth.cpp tec/commands/info.cpp tec/commands/diff.cpp tec/commands/convert.cpp tec/commands/geodesic.cpp
          tec/commands/laplace.cpp tec/commands/eigs.cpp tec/commands/target.cpp tec/commands/cover.cpp
          tec/commands/eval.cpp tec/commands/collect.cpp tec/commands/track.cpp tec/commands/reach.cpp tec/commands/plan.cpp tec/commands/view.cpp
          FLOORS plot view robot eval coverage target synth geodesic spectral laplace info diff geometry io)
# Each command file brings its floor's names in (using namespace coverage; …): in a unity build
# (the sanitizer build's) they would meet in one translation unit, so the commands compile file by file.
set_target_properties(tec_commands PROPERTIES UNITY_BUILD OFF)
# cli: the command line (CLI11): cli::Tool parses argv and runs a command with itself as the
# context. The only floor that links CLI11.
tec_floor(cli SOURCES tec/cli/tool.cpp tec/cli/config_file.cpp FLOORS commands io PUBLIC CLI11::CLI11 OpenMP::OpenMP_CXX)

# In the sanitizer build the commands are compiled unoptimized: they are glue between the
# command line and the floors (the work is in the floors, which keep -O1), and -O0 compiles them
# in two thirds of the time.
if(TEC_SANITIZE)
  target_compile_options(tec_commands PRIVATE -O0)
endif()

# The whole library in one name, for programs that use everything (tec::tec).
add_library(tec INTERFACE)
target_link_libraries(tec INTERFACE tec_cli tec_commands)
add_library(tec::tec ALIAS tec)

# ROS 1 bags (tec-bag) through Debian's ROS libraries (librosbag-storage-dev, libsensor-msgs-dev,
# libgeometry-msgs-dev, libtrajectory-msgs-dev, libnav-msgs-dev). Their CMake configs run catkin's templates with a Python that has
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
  # Header-only message packages whose CMake configs would ask for catkin: found by their headers.
  find_path(TEC_TRAJECTORY_MSGS_INCLUDE trajectory_msgs/JointTrajectory.h)
  find_path(TEC_NAV_MSGS_INCLUDE nav_msgs/Path.h)
  if(rosbag_storage_FOUND AND sensor_msgs_FOUND AND geometry_msgs_FOUND AND TEC_TRAJECTORY_MSGS_INCLUDE AND TEC_NAV_MSGS_INCLUDE)
    # ROS 2 bags: tec's reader of rosbag2's MCAP and sqlite3 storage (Debian has no ROS 2).
    pkg_check_modules(TEC_ROS2_STORAGE REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
    # bag: ROS 1 and ROS 2 bags read into logs and clouds.
    tec_floor(bag SOURCES tec/bag/bag.cpp tec/bag/ros2.cpp tec/bag/cdr.cpp tec/bag/mcap.cpp tec/bag/mcap_writer.cpp
                      tec/bag/trajectory.cpp FLOORS robot io
              PUBLIC ${rosbag_storage_LIBRARIES} rostime cpp_common roscpp_serialization console_bridge
              PRIVATE PkgConfig::TEC_ROS2_STORAGE)
    target_include_directories(tec_bag SYSTEM PUBLIC ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
                               ${geometry_msgs_INCLUDE_DIRS} ${TEC_TRAJECTORY_MSGS_INCLUDE} ${TEC_NAV_MSGS_INCLUDE})
    # tec-bag's commands: a second target of the commands floor, so that only tec-bag links ROS.
    tec_floor(commands_bag DIR commands SOURCES tec/commands/bag.cpp FLOORS commands bag robot io)
    set_target_properties(tec_commands_bag PROPERTIES UNITY_BUILD OFF)
    if(TEC_SANITIZE)
      target_compile_options(tec_commands_bag PRIVATE -O0)  # glue, as tec_commands above
    endif()
  elseif(TEC_WITH_ROS STREQUAL "ON")
    message(FATAL_ERROR "TEC_WITH_ROS=ON but the ROS bag libraries were not found (scripts/install-deps.sh installs them)")
  else()
    message(WARNING "ROS bag libraries not found: tec-bag is not built (scripts/install-deps.sh installs them)")
  endif()
endif()

# The floors as a manifest (targets, folders, sources, floors linked), checked now and by ctest.
get_property(tec_floors GLOBAL PROPERTY TEC_FLOORS)
set(manifest "set(TEC_FLOORS \"${tec_floors}\")\n")
foreach(f IN LISTS tec_floors)
  foreach(what DIR SOURCES FLOORS)
    get_property(v GLOBAL PROPERTY TEC_FLOOR_${f}_${what})
    string(APPEND manifest "set(TEC_FLOOR_${f}_${what} \"${v}\")\n")
  endforeach()
endforeach()
set(TEC_FLOOR_MANIFEST ${PROJECT_BINARY_DIR}/floors.cmake CACHE INTERNAL "")
file(WRITE ${TEC_FLOOR_MANIFEST} "${manifest}")
set(TEC_FLOOR_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(${PROJECT_SOURCE_DIR}/cmake/check_floors.cmake)
