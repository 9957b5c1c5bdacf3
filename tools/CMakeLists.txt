set(TEC_TOOLS tec-info tec-synth tec-diff tec-convert tec-laplace tec-eigs tec-target tec-cover tec-eval tec-track tec-collect tec-geodesic)
foreach(t ${TEC_TOOLS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE tec tec_warnings)
  install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
set(TEC_TOOLS ${TEC_TOOLS} PARENT_SCOPE)

# tec-view embeds a viewer bundled at build time from npm packages (three.js, esbuild), pinned
# by share/tec/view/package-lock.json: npm ci into the build tree, esbuild, a header of bytes.
find_program(TEC_NPM npm)
find_program(TEC_NODE NAMES node nodejs)
if(TEC_NPM AND TEC_NODE)
  set(view_src ${PROJECT_SOURCE_DIR}/share/tec/view)
  set(view_bin ${CMAKE_CURRENT_BINARY_DIR}/view)
  add_custom_command(OUTPUT ${view_bin}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${view_bin}
    COMMAND ${CMAKE_COMMAND} -E copy ${view_src}/package.json ${view_src}/package-lock.json ${view_bin}/
    COMMAND ${TEC_NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error --prefix ${view_bin}
    DEPENDS ${view_src}/package.json ${view_src}/package-lock.json
    COMMENT "npm ci: three.js and esbuild for tec-view")
  add_custom_command(OUTPUT ${view_bin}/viewer.min.js
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${view_bin}/node_modules ${view_bin}/node_modules/.bin/esbuild
            ${view_src}/src/viewer.js --bundle --minify --format=iife --legal-comments=none --log-level=warning
            --outfile=${view_bin}/viewer.min.js
    DEPENDS ${view_src}/src/viewer.js ${view_bin}/node_modules/.package-lock.json
    COMMENT "esbuild: the tec-view viewer")
  add_custom_command(OUTPUT ${view_bin}/viewer_bundle.hpp
    COMMAND ${CMAKE_COMMAND} -DJS=${view_bin}/viewer.min.js -DLICENSE=${view_bin}/node_modules/three/LICENSE
            -DOUT=${view_bin}/viewer_bundle.hpp -P ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake
    DEPENDS ${view_bin}/viewer.min.js ${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake)
  add_custom_target(tec_view_bundle DEPENDS ${view_bin}/viewer_bundle.hpp)
  add_executable(tec-view tec-view.cpp)
  add_dependencies(tec-view tec_view_bundle)
  target_include_directories(tec-view PRIVATE ${view_bin})
  target_link_libraries(tec-view PRIVATE tec tec_warnings)
  install(TARGETS tec-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND TEC_TOOLS tec-view)
  set(TEC_TOOLS ${TEC_TOOLS} PARENT_SCOPE)
else()
  message(WARNING "npm and node not found: tec-view is not built (scripts/install-deps.sh installs them)")
endif()

# tec-bag: built when lib/ found Debian's ROS bag libraries (the bag floor and its commands).
if(TARGET tec_bag)
  add_executable(tec-bag tec-bag.cpp)
  target_link_libraries(tec-bag PRIVATE tec_commands_bag tec_cli tec_warnings)
  install(TARGETS tec-bag RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND TEC_TOOLS tec-bag)
  set(TEC_TOOLS ${TEC_TOOLS} PARENT_SCOPE)
endif()

# A tool's main declares options and calls one command: in the sanitizer build it compiles
# unoptimized, in under half the time (CLI11's templates), and runs no slower.
if(TEC_SANITIZE)
  foreach(t ${TEC_TOOLS})
    target_compile_options(${t} PRIVATE -O0)
  endforeach()
endif()

# Every tool in one target: what scripts/demo.sh builds (a new tool cannot be left out of it).
add_custom_target(tec-tools)
add_dependencies(tec-tools ${TEC_TOOLS})
