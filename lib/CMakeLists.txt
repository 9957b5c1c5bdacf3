configure_file(tec/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tec/core/version.hpp @ONLY)

# tec_core: the parts without third-party dependencies beyond Eigen (also what the fuzzers link).
add_library(tec_core STATIC
  tec/core/error.cpp
  tec/core/strings.cpp
  tec/io/ply.cpp
  tec/io/bytes.cpp
  tec/io/cloud.cpp
)
target_include_directories(tec_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tec_core PUBLIC Eigen3::Eigen PRIVATE tec_warnings)

add_library(tec STATIC
  tec/io/text.cpp
  tec/io/mesh.cpp
  tec/io/h5.cpp
  tec/io/cloud_h5.cpp
  tec/io/atomic.cpp
  tec/io/format.cpp
  tec/io/cloud_io.cpp
  tec/geometry/kdtree.cpp
  tec/geometry/order.cpp
  tec/geometry/filters.cpp
  tec/synth/synth.cpp
  tec/info/info.cpp
  tec/diff/diff.cpp
  tec/laplace/fans.cpp
  tec/laplace/tufted.cpp
  tec/laplace/laplace.cpp
  tec/laplace/laplace_h5.cpp
  tec/laplace/laplace_tool.cpp
  tec/spectral/cholmod.cpp
  tec/spectral/eigs.cpp
  tec/spectral/lanczos.cpp
  tec/target/target.cpp
  tec/target/target_h5.cpp
  tec/target/build.cpp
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
  tec/eval/table.cpp
  tec/view/view.cpp
  tec/cga/cga.cpp
  tec/robot/robot.cpp
  tec/robot/controller.cpp
  tec/robot/replay.cpp
  tec/robot/simulate.cpp
  tec/io/derive.cpp
  tec/spectral/eigs_h5.cpp
  tec/cli/tool.cpp
  tec/cli/progress.cpp
  tec/cli/units.cpp

)
if(TEC_WITH_PCL)
  target_sources(tec PRIVATE tec/io/pcd.cpp)
  target_compile_definitions(tec PRIVATE TEC_WITH_PCL=1)
  target_include_directories(tec SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(tec PRIVATE ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
endif()
target_link_libraries(tec
  PUBLIC tec_core nlohmann_json::nlohmann_json CLI11::CLI11 OpenMP::OpenMP_CXX Threads::Threads
         tec_hdf5 tec_cholmod
  PRIVATE tec_warnings assimp::assimp tec_stb PkgConfig::CAIRO tec_urdfdom tec_kdl)
target_include_directories(tec SYSTEM PUBLIC $<TARGET_PROPERTY:nanoflann::nanoflann,INTERFACE_INCLUDE_DIRECTORIES>)
