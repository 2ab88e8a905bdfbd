# The headless renderer: library `superdem_render`, command `superdem-render`, tests
# `superdem_render_tests`. Expects the parent to define `superdem_lib` (include dir src/, with
# Eigen3, nlohmann_json, CLI11 and fmt), to call enable_testing() and find_package(GTest).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)

add_library(superdem_render STATIC
  camera.cpp cli.cpp colour.cpp gl_context.cpp legend.cpp occlusion.cpp png_io.cpp renderer.cpp
  scene_build.cpp scene_io.cpp state_input.cpp structure.cpp superball_mesh.cpp visibility.cpp)
target_include_directories(superdem_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(superdem_render PUBLIC superdem_lib PkgConfig::OSMESA PNG::PNG)

add_executable(superdem-render main.cpp)
target_link_libraries(superdem-render PRIVATE superdem_render)

if(TARGET GTest::gtest_main)
  include(GoogleTest)
  file(GLOB SUPERDEM_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(superdem_render_tests ${SUPERDEM_RENDER_TEST_SOURCES})
  target_link_libraries(superdem_render_tests PRIVATE superdem_render GTest::gtest GTest::gtest_main)
  target_compile_definitions(superdem_render_tests PRIVATE
    SUPERDEM_RENDER_BINARY="$<TARGET_FILE:superdem-render>"
    SUPERDEM_ANCHORS="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/anchors")
  add_dependencies(superdem_render_tests superdem-render)
  gtest_discover_tests(superdem_render_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
