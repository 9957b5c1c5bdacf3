cmake_minimum_required(VERSION 3.18)
project(tec_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
# Only the floors it uses: the Laplacian, the eigensolver and the coverage loop, so neither
# CLI11 nor Cairo is looked for or linked (test_install.sh checks the link line).
find_package(tec 0.1 REQUIRED COMPONENTS laplace spectral coverage)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tec::laplace tec::spectral tec::coverage)
