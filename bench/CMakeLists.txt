find_package(benchmark REQUIRED)

add_executable(bench_rbd bench_rbd.cpp)
target_link_libraries(bench_rbd PRIVATE idmpc benchmark::benchmark idmpc_warnings)
if(mujoco_FOUND)
  target_link_libraries(bench_rbd PRIVATE mujoco::mujoco)
  target_compile_definitions(bench_rbd PRIVATE IDMPC_HAVE_MUJOCO=1)
endif()
set_target_properties(bench_rbd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(bench_derivatives bench_derivatives.cpp)
target_link_libraries(bench_derivatives PRIVATE idmpc benchmark::benchmark idmpc_warnings)
if(mujoco_FOUND)
  target_link_libraries(bench_derivatives PRIVATE mujoco::mujoco)
  target_compile_definitions(bench_derivatives PRIVATE IDMPC_HAVE_MUJOCO=1)
endif()
set_target_properties(bench_derivatives PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(bench_ocp bench_ocp.cpp)
target_link_libraries(bench_ocp PRIVATE idmpc benchmark::benchmark idmpc_warnings)
set_target_properties(bench_ocp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(bench_parallel_for bench_parallel_for.cpp)
target_link_libraries(bench_parallel_for PRIVATE idmpc benchmark::benchmark idmpc_warnings)
set_target_properties(bench_parallel_for PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# The update profile uses the twist experiment's problem set-up.
if(TARGET idmpc_experiments)
  add_executable(bench_update bench_update.cpp)
  target_link_libraries(bench_update PRIVATE idmpc_experiments benchmark::benchmark idmpc_warnings)
  set_target_properties(bench_update PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
