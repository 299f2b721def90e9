find_package(benchmark REQUIRED)

add_executable(bench_rbd bench_rbd.cpp)
target_link_libraries(bench_rbd PRIVATE idmpc benchmark::benchmark idmpc_warnings)
if(mujoco_FOUND)
  target_link_libraries(bench_rbd PRIVATE mujoco::mujoco)
  target_compile_definitions(bench_rbd PRIVATE IDMPC_HAVE_MUJOCO=1)
endif()
set_target_properties(bench_rbd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
