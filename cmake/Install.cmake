# cmake --install: the tools, their data and manual pages, and the library for other programs:
# headers, the static libraries, a CMake package (find_package(tec) → tec::tec) and tec.pc.
# Everything is relative to the prefix, so an installed tree can be moved.
# A page only for the tools this build made (tec-bag is optional).
foreach(page IN LISTS TEC_TOOLS)
  install(FILES man/${page}.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endforeach()
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man5 FILES_MATCHING PATTERN "*.5")
# The viewer's sources and npm manifests are build inputs: tec-view embeds the bundle.
install(DIRECTORY share/tec DESTINATION ${CMAKE_INSTALL_DATADIR} PATTERN view EXCLUDE)

install(DIRECTORY lib/tec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/lib/generated/tec/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tec/core)
set(tec_exported tec tec_core tec_warnings tec_hdf5 tec_cholmod tec_stb tec_urdfdom tec_kdl)
install(TARGETS ${tec_exported} EXPORT tecTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(tec_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/tec)
install(EXPORT tecTargets NAMESPACE tec:: DESTINATION ${tec_cmake_dir})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tecConfig.cmake.in ${PROJECT_BINARY_DIR}/tecConfig.cmake INSTALL_DESTINATION ${tec_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tecConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tecConfig.cmake ${PROJECT_BINARY_DIR}/tecConfigVersion.cmake DESTINATION ${tec_cmake_dir})

# pkg-config: the prefix is found from the .pc file's own place (${pcfiledir}), so it moves too.
file(RELATIVE_PATH tec_pc_to_prefix /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
set(tec_pc_requires "eigen3 nlohmann_json CLI11 nanoflann hdf5-serial urdfdom orocos-kdl stb assimp cairo")
configure_file(cmake/tec.pc.in ${PROJECT_BINARY_DIR}/tec.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/tec.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
