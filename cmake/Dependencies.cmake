# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)

# SuiteSparse 5.x on Debian ships no CMake package: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
# OpenBLAS (serial: tec runs its own threads) for the eigensolver's dense basis work; linked
# directly, so its routines also serve CHOLMOD's supernodal kernels whatever libblas.so.3 is.
find_library(TEC_OPENBLAS_LIBRARY openblas REQUIRED)
add_library(tec_cholmod INTERFACE)
target_include_directories(tec_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(tec_cholmod INTERFACE ${TEC_OPENBLAS_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

add_library(tec_hdf5 INTERFACE)
target_include_directories(tec_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(tec_hdf5 INTERFACE ${HDF5_DEFINITIONS})
# libhdf5 linked statically (libhdf5-dev ships the archive): Debian's shared libhdf5 needs
# libcurl for its S3 driver, and libcurl some 30 more libraries (TLS, Kerberos, LDAP) whose
# loading and constructors cost every tool about 7 ms of CPU at start, more than the whole
# work on a small capture. From the archive only the objects tec calls are linked (the S3
# driver is not), so libcurl is not needed. TEC_STATIC_HDF5=OFF links the shared library.
option(TEC_STATIC_HDF5 "Link libhdf5 statically (tools start without libcurl and its dependencies)" ON)
set(tec_hdf5_archive "")
if(TEC_STATIC_HDF5)
  foreach(lib IN LISTS HDF5_C_LIBRARIES)
    if(lib MATCHES "/libhdf5(_serial)?\\.so$")
      get_filename_component(dir "${lib}" DIRECTORY)
      find_file(TEC_HDF5_ARCHIVE NAMES libhdf5.a libhdf5_serial.a HINTS "${dir}" NO_DEFAULT_PATH)
    endif()
  endforeach()
  if(TEC_HDF5_ARCHIVE)
    set(tec_hdf5_archive "${TEC_HDF5_ARCHIVE}")
  else()
    message(STATUS "tec: no static libhdf5 next to ${HDF5_C_LIBRARIES}; linking the shared one")
  endif()
endif()
if(tec_hdf5_archive)
  # What the archive's linked objects need: szip/libaec and zlib for the filters, libdl, libm.
  find_library(TEC_SZ_LIBRARY sz REQUIRED)
  find_library(TEC_Z_LIBRARY z REQUIRED)
  target_link_libraries(tec_hdf5 INTERFACE "${tec_hdf5_archive}" ${TEC_SZ_LIBRARY} ${TEC_Z_LIBRARY} ${CMAKE_DL_LIBS} m)
else()
  target_link_libraries(tec_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
endif()

if(TEC_WITH_PCL)
  # Only io: PCL pulls in VTK and Boost, so it stays confined to one source file.
  find_package(PCL 1.12 REQUIRED COMPONENTS common io filters kdtree)
  # The two libraries by file: PCL's CMake targets drag VTK (and MPI's C targets) into every
  # program that finds tec, which only calls into these two.
  find_library(TEC_PCL_IO_LIBRARY pcl_io HINTS ${PCL_LIBRARY_DIRS} REQUIRED)
  find_library(TEC_PCL_COMMON_LIBRARY pcl_common HINTS ${PCL_LIBRARY_DIRS} REQUIRED)
  add_library(tec_pcl INTERFACE)
  target_link_libraries(tec_pcl INTERFACE ${TEC_PCL_IO_LIBRARY} ${TEC_PCL_COMMON_LIBRARY})
endif()

# stb_image (Debian libstb-dev: the implementation is compiled into libstb) reads mask images.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)
add_library(tec_stb INTERFACE)
target_include_directories(tec_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(tec_stb INTERFACE ${STB_LIBRARY})

# Cairo draws tec-eval's figures (PNG and SVG).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# urdfdom reads robot models (URDF).
find_package(urdfdom REQUIRED)
add_library(tec_urdfdom INTERFACE)
target_include_directories(tec_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(tec_urdfdom INTERFACE ${urdfdom_LIBRARIES})

# Orocos KDL: the arm's dynamics in simulation (and an independent check in tests).
find_package(orocos_kdl REQUIRED)
add_library(tec_kdl INTERFACE)
target_include_directories(tec_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(tec_kdl INTERFACE ${orocos_kdl_LIBRARIES})
