add_executable(idmpc_cli main.cpp info_command.cpp)
set_target_properties(idmpc_cli PROPERTIES OUTPUT_NAME idmpc RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(idmpc_cli PRIVATE idmpc idmpc_warnings CLI11::CLI11)
install(TARGETS idmpc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
