# workflow (issue 6): YAML pipelines of stages (fracsim, mapper, assim, any command) run in
# dependency order, skipped when their inputs, configuration and executable are unchanged.
add_library(workflows_lib src/workflow.cpp src/hash.cpp src/run.cpp)
target_include_directories(workflows_lib PUBLIC include)
target_link_libraries(workflows_lib PUBLIC common)
target_compile_options(workflows_lib PRIVATE -Wall -Wextra)
add_executable(workflow main.cpp)
target_link_libraries(workflow PRIVATE workflows_lib CLI11::CLI11)
