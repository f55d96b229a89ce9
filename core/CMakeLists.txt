# derail_core: scenario compiler, Bullet world, fixed-step loop, recording.
file(GLOB DERAIL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/impact/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/alignment/*.cpp)
add_library(derail_core STATIC ${DERAIL_CORE_SOURCES})
target_include_directories(derail_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(derail_core
  PUBLIC derail_options Eigen3::Eigen
  PRIVATE PkgConfig::BULLET yaml-cpp Threads::Threads)
