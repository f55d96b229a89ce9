add_executable(derail main.cpp plot.cpp validate.cpp signals.cpp sweep_cmd.cpp)
target_link_libraries(derail PRIVATE derail_core derail_render)
# `derail validate` finds the study's scenarios here unless --scenarios says.
target_compile_definitions(derail PRIVATE DERAIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
