find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The experiments and commands, as a library the tests link too.
add_library(idmpc_apps STATIC
  experiments/chain_problem.cpp
  experiments/swingup_experiment.cpp
  experiments/sweep_experiment.cpp
  sweep_command.cpp
  experiments/twist_experiment.cpp
  twist_command.cpp
  output.cpp
  process.cpp
  info_command.cpp
  swingup_command.cpp
  main_command.cpp)
target_include_directories(idmpc_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(idmpc_apps PUBLIC idmpc CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE idmpc_warnings)
target_compile_definitions(idmpc_apps PRIVATE
  IDMPC_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  IDMPC_INSTALL_TOOLS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/idmpc/tools"
  IDMPC_PLOT_PYTHON="${IDMPC_PLOT_PYTHON}")
target_link_libraries(idmpc_apps PUBLIC idmpc_mujoco)
if(TARGET idmpc_ipopt)
  target_link_libraries(idmpc_apps PUBLIC idmpc_ipopt)
  target_compile_definitions(idmpc_apps PUBLIC IDMPC_HAVE_IPOPT=1)
endif()

add_executable(idmpc_cli main.cpp)
set_target_properties(idmpc_cli PROPERTIES OUTPUT_NAME idmpc RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(idmpc_cli PRIVATE idmpc_apps idmpc_warnings)
install(TARGETS idmpc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/idmpc/tools
  FILES_MATCHING PATTERN "*.py")
