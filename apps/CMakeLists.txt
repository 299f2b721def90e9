find_package(yaml-cpp REQUIRED)

# The commands of the idmpc program (the experiments themselves are idmpc::experiments).
add_library(idmpc_apps STATIC
  info_command.cpp
  swingup_command.cpp
  sweep_command.cpp
  twist_command.cpp
  walk_command.cpp
  main_command.cpp
  guard.cpp
  options.cpp
  output.cpp
  process.cpp)
target_include_directories(idmpc_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(idmpc_apps PUBLIC idmpc_experiments CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp idmpc_warnings)
target_compile_definitions(idmpc_apps PRIVATE
  IDMPC_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  IDMPC_INSTALL_TOOLS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/idmpc/tools"
  IDMPC_PLOT_PYTHON="${IDMPC_PLOT_PYTHON}")

add_executable(idmpc_cli main.cpp)
# <prefix>/bin/idmpc finds <prefix>/lib/libidmpc_*.so wherever the prefix is.
file(RELATIVE_PATH IDMPC_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(idmpc_cli PROPERTIES OUTPUT_NAME idmpc RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/${IDMPC_BIN_TO_LIB}")
target_link_libraries(idmpc_cli PRIVATE idmpc_apps idmpc_warnings)
install(TARGETS idmpc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/idmpc/tools
  FILES_MATCHING PATTERN "*.py")
