find_package(GTest REQUIRED)
include(GoogleTest)

# Test support: random states and the MuJoCo reference (an independent engine).
add_library(idmpc_test_support STATIC support/random_state.cpp support/finite_differences.cpp
  support/dense_kkt.cpp support/shooting_checks.cpp ocp/ocp_fixtures.cpp)
target_include_directories(idmpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(idmpc_test_support PUBLIC idmpc GTest::gtest)
if(mujoco_FOUND)
  target_sources(idmpc_test_support PRIVATE support/mujoco_reference.cpp)
  target_link_libraries(idmpc_test_support PUBLIC mujoco::mujoco)
  target_compile_definitions(idmpc_test_support PUBLIC IDMPC_HAVE_MUJOCO=1)
endif()

function(idmpc_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE idmpc_test_support idmpc_warnings GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

idmpc_add_test(test_spatial rbd/test_spatial.cpp)
idmpc_add_test(test_lie rbd/test_lie.cpp)
idmpc_add_test(test_urdf_errors rbd/test_urdf_errors.cpp)
idmpc_add_test(test_srdf rbd/test_srdf.cpp)
target_link_libraries(test_srdf PRIVATE GTest::gmock)
idmpc_add_test(test_size_errors rbd/test_size_errors.cpp)
idmpc_add_test(test_model rbd/test_model.cpp)
idmpc_add_test(test_real_robots rbd/test_real_robots.cpp)
idmpc_add_test(test_rnea_derivatives rbd/test_rnea_derivatives.cpp)
idmpc_add_test(test_more_derivatives rbd/test_more_derivatives.cpp)
idmpc_add_test(test_inverse_dynamics_ocp ocp/test_inverse_dynamics_ocp.cpp)
idmpc_add_test(test_forward_dynamics_ocp ocp/test_forward_dynamics_ocp.cpp)
idmpc_add_test(test_contact_schedule ocp/test_contact_schedule.cpp)
idmpc_add_test(test_gait ocp/test_gait.cpp)
idmpc_add_test(test_touchdown ocp/test_touchdown.cpp)
target_link_libraries(test_touchdown PRIVATE idmpc_experiments)
idmpc_add_test(test_cost ocp/test_cost.cpp)
idmpc_add_test(test_inequalities ocp/test_inequalities.cpp)
idmpc_add_test(test_nmpc mpc/test_nmpc.cpp)
idmpc_add_test(test_solver_double mpc/test_solver_double.cpp)
target_link_libraries(test_nmpc PRIVATE idmpc_experiments)
idmpc_add_test(test_measurement sim/test_measurement.cpp)
idmpc_add_test(test_rigid_body_sim sim/test_rigid_body_sim.cpp)
idmpc_add_test(test_parallel_for util/test_parallel_for.cpp)
idmpc_add_test(test_resources ocp/test_resources.cpp)
target_link_libraries(test_resources PRIVATE idmpc_experiments)
idmpc_add_test(test_riccati solvers/test_riccati.cpp)
idmpc_add_test(test_newton solvers/test_newton.cpp)
target_link_libraries(test_newton PRIVATE idmpc_experiments)
idmpc_add_test(test_newton_fd solvers/test_newton_fd.cpp)
target_link_libraries(test_newton_fd PRIVATE idmpc_experiments)
idmpc_add_test(test_interior_point solvers/test_interior_point.cpp)
target_link_libraries(test_interior_point PRIVATE idmpc_experiments)
idmpc_add_test(test_cgmres_solver solvers/test_cgmres_solver.cpp)
target_link_libraries(test_cgmres_solver PRIVATE idmpc_experiments)
idmpc_add_test(test_walk_output experiments/test_walk_output.cpp)
target_link_libraries(test_walk_output PRIVATE idmpc_experiments nlohmann_json::nlohmann_json)
if(mujoco_FOUND)
  idmpc_add_test(test_twist sim/test_twist.cpp)
  target_link_libraries(test_twist PRIVATE idmpc_experiments)
  idmpc_add_test(test_walk sim/test_walk.cpp)
  target_link_libraries(test_walk PRIVATE idmpc_experiments)
  idmpc_add_test(test_mujoco_video sim/test_mujoco_video.cpp)
  target_link_libraries(test_mujoco_video PRIVATE idmpc_mujoco)
  idmpc_add_test(test_mjcf_generator sim/test_mjcf_generator.cpp)
  target_link_libraries(test_mjcf_generator PRIVATE idmpc_mujoco)
endif()
if(TARGET idmpc_ipopt)
  idmpc_add_test(test_ipopt_nmpc baselines/test_ipopt_nmpc.cpp)
  target_link_libraries(test_ipopt_nmpc PRIVATE idmpc_ipopt)
  idmpc_add_test(test_ipopt_multiple_shooting baselines/test_ipopt_multiple_shooting.cpp)
  target_link_libraries(test_ipopt_multiple_shooting PRIVATE idmpc_experiments)
endif()
if(mujoco_FOUND)
  idmpc_add_test(test_dynamics_mujoco rbd/test_dynamics_mujoco.cpp)
endif()

# The allocation test needs the library compiled with EIGEN_RUNTIME_NO_MALLOC, so that every
# Eigen heap allocation inside the algorithms is checked.
get_target_property(IDMPC_RBD_SOURCES idmpc_rbd SOURCES)
get_target_property(IDMPC_OCP_SOURCES idmpc_ocp SOURCES)
get_target_property(IDMPC_SOLVERS_SOURCES idmpc_solvers SOURCES)
set(IDMPC_LIB_SOURCES ${IDMPC_RBD_SOURCES} ${IDMPC_OCP_SOURCES} ${IDMPC_SOLVERS_SOURCES})
list(TRANSFORM IDMPC_LIB_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
add_executable(test_no_malloc rbd/test_no_malloc.cpp ocp/test_ocp_no_malloc.cpp support/random_state.cpp
  ocp/ocp_fixtures.cpp ${IDMPC_LIB_SOURCES})
target_include_directories(test_no_malloc PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
# Eigen checks the malloc guard with eigen_assert, so this target keeps assertions on.
target_compile_options(test_no_malloc PRIVATE -UNDEBUG $<$<BOOL:${IDMPC_NATIVE}>:-march=native>)
target_compile_definitions(test_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC
  IDMPC_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models" IDMPC_INSTALL_MODEL_DIR="${IDMPC_INSTALL_MODEL_DIR}")
target_link_libraries(test_no_malloc PRIVATE Eigen3::Eigen Threads::Threads PkgConfig::URDFDOM PkgConfig::TINYXML
  PkgConfig::CONSOLE_BRIDGE yaml-cpp GTest::gtest_main)
gtest_discover_tests(test_no_malloc DISCOVERY_TIMEOUT 60)

# The installed package must be usable by another CMake project.
# The perturbed-twist consumer needs MuJoCo and Ipopt; a sanitized build skips it (a 1 s
# ANYmal closed loop, like the closed-loop tests the sanitized run leaves out).
if(TARGET idmpc_mujoco AND TARGET idmpc_ipopt AND NOT IDMPC_SANITIZE)
  set(IDMPC_INSTALL_TEST_FULL ON)
else()
  set(IDMPC_INSTALL_TEST_FULL OFF)
endif()
if(TARGET idmpc_python)
  set(IDMPC_INSTALL_TEST_PYTHON -DPYTHON=${Python_EXECUTABLE} -DPYTHON_PACKAGE_DIR=${IDMPC_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWITH_MUJOCO_AND_IPOPT=${IDMPC_INSTALL_TEST_FULL} ${IDMPC_INSTALL_TEST_PYTHON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

# The command-line program as a user runs it: hostile output folders, a missing interpreter.
if(TARGET idmpc_cli)
  add_executable(test_output_paths apps/test_output_paths.cpp)
  target_link_libraries(test_output_paths PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
    idmpc_warnings)
  target_compile_definitions(test_output_paths PRIVATE IDMPC_CLI_PATH="$<TARGET_FILE:idmpc_cli>")
  add_dependencies(test_output_paths idmpc_cli)
  gtest_discover_tests(test_output_paths DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_executable(test_options apps/test_options.cpp)
  target_link_libraries(test_options PRIVATE idmpc_apps GTest::gtest_main idmpc_warnings)
  gtest_discover_tests(test_options DISCOVERY_TIMEOUT 60)
  add_executable(test_guard apps/test_guard.cpp)
  target_link_libraries(test_guard PRIVATE idmpc_apps GTest::gtest_main idmpc_warnings)
  gtest_discover_tests(test_guard DISCOVERY_TIMEOUT 60)
endif()

# The layers: no header or source includes a header of a higher layer (docs/layers.md).
add_test(NAME layers_point_down
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P
          ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)

# No shell anywhere in the tree: every child process gets an argument vector.
add_test(NAME no_shell_in_sources
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P
          ${CMAKE_CURRENT_SOURCE_DIR}/security/check_no_shell.cmake)

# The Python module's tests (tests/python, pytest), each file a test, with the C++ reference
# program they compare the bindings with.
if(TARGET idmpc_python)
  add_executable(cpp_reference python/cpp_reference.cpp)
  target_link_libraries(cpp_reference PRIVATE idmpc_experiments nlohmann_json::nlohmann_json idmpc_warnings)
  file(GLOB idmpc_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${idmpc_python_tests})
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME Python.${stem}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.${stem} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;IDMPC_CPP_REFERENCE=$<TARGET_FILE:cpp_reference>;MPLBACKEND=Agg")
  endforeach()
endif()
if(TARGET idmpc_python)
  add_test(NAME Python.pip_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${Python_EXECUTABLE})
  set_tests_properties(Python.pip_install PROPERTIES TIMEOUT 900)
endif()
