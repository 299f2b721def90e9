# examples/: programs written as a user would write them, against the library alone; the test
# suite builds and runs each.
add_executable(reach_target reach_target.cpp)
target_link_libraries(reach_target PRIVATE idmpc)
if(IDMPC_BUILD_TESTS)
  add_test(NAME Example.ReachTarget COMMAND reach_target ${CMAKE_CURRENT_SOURCE_DIR}/arm7.urdf)
endif()
