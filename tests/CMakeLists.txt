find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests of core/ (one file per concern, mirroring core/src).
file(GLOB DERAIL_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(derail_core_tests ${DERAIL_CORE_TESTS})
# Bullet too: test_face_contact checks the closed-form contact against its GJK and EPA.
target_link_libraries(derail_core_tests PRIVATE derail_core GTest::gtest_main PkgConfig::BULLET)
target_compile_definitions(derail_core_tests PRIVATE
  DERAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DERAIL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(derail_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Command-line tests: exit codes, nothing written on bad input, --force.
add_test(NAME app.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.cli PROPERTIES TIMEOUT 600)

# The bad-input corpus (data/bad/README.md): each case exits 2 with its
# one-line error and writes nothing.
add_test(NAME app.bad_corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_bad_corpus.sh
  $<TARGET_FILE:derail> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
set_tests_properties(app.bad_corpus PROPERTIES TIMEOUT 600)

# Hardening of the command line: SIGINT/SIGTERM, unstable runs, limits.
add_test(NAME app.hardening COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_hardening.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.hardening PROPERTIES TIMEOUT 600)

# `derail plot`: PNGs by gnuplot, missing gnuplot, bad run directory.
add_test(NAME app.plot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_plot.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.plot PROPERTIES TIMEOUT 600)
# Regression checks: `derail check` passes the shipped scenarios' expect:
# limits and fails a deliberately tight one (docs/expect.md).
add_test(NAME app.check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_check.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.check PROPERTIES TIMEOUT 1200)

# `derail validate`: the report's rows are its runs' results, and the
# committed docs/validation/validation.md is current.
add_test(NAME app.validate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_validate.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.validate PROPERTIES TIMEOUT 600)

# Rendering (render/): frames, golden image, geometry, determinism, backends.
# Run without a display, as on CI machines.
file(GLOB DERAIL_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
add_executable(derail_render_tests ${DERAIL_RENDER_TESTS})
target_link_libraries(derail_render_tests PRIVATE derail_render GTest::gtest_main)
target_compile_definitions(derail_render_tests PRIVATE DERAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(derail_render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

# `derail run` renders, `derail render` renders the same bytes from the pose
# log, --no-render, --video, ffmpeg missing, --camera, EGL.
add_test(NAME render.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render/test_render_cli.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(render.cli PROPERTIES TIMEOUT 600 ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

# `derail sweep` and `sweep-merge` (docs/sweeps.md): --jobs 1 = --jobs 2,
# shards + merge = unsharded, resume after a stop or SIGTERM, bad input.
add_test(NAME app.sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/test_sweep.sh
  $<TARGET_FILE:derail> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.sweep PROPERTIES TIMEOUT 600)
