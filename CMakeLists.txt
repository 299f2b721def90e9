cmake_minimum_required(VERSION 3.22)
project(idmpc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(IDMPC_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(IDMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(IDMPC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(IDMPC_BUILD_APPS "Build the idmpc command-line program" ON)
option(IDMPC_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
# The interpreter that draws the figures (Debian's, which has python3-matplotlib). It is run
# by its absolute path, never looked up in PATH; $IDMPC_PYTHON overrides it at run time.
set(IDMPC_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Absolute path of the plotting Python")

# AddressSanitizer + UndefinedBehaviorSanitizer for every target of the tree (the libraries,
# the program, the tests and the benchmarks); README "Tests" says how the test command runs it.
# The libraries carry the flags in their interface too, like -march=native: a program built
# against an installed sanitized idmpc (the install test's consumer) must link the sanitizer
# runtimes first, as ASan requires, and must be compiled with them, because Eigen allocates
# differently under ASan (its aligned malloc, not malloc), so a vector allocated in idmpc and
# freed in the program would be a bad free. Any undefined behaviour aborts: no recovery.
option(IDMPC_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
set(IDMPC_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
if(IDMPC_SANITIZE)
  add_compile_options(${IDMPC_SANITIZE_FLAGS})
  add_link_options(${IDMPC_SANITIZE_FLAGS})
  # The flatten and always_inline attributes of the src/rbd sweeps (src/rbd/forward_pass.hpp)
  # only speed them up; instrumented, they make GCC spend minutes on each of those files, so
  # the sanitized build leaves them out.
  add_compile_definitions(IDMPC_NO_FLATTEN)
  # Likewise the Riccati recursion's fixed-size stages (src/solvers/riccati.cpp): the sanitized
  # build instantiates the four-link arm's sizes only, which still puts the fixed-size code
  # under the sanitizers, instead of every arm from two to four links.
  add_compile_definitions(IDMPC_RICCATI_FEW_FIXED_SIZES)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
find_package(Threads REQUIRED)
# The robot file (src/rbd/robot_file.cpp) and the settings files of the command line.
find_package(yaml-cpp REQUIRED)

add_library(idmpc_warnings INTERFACE)
target_compile_options(idmpc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-maybe-uninitialized)

set(IDMPC_INSTALL_MODEL_DIR "${CMAKE_INSTALL_FULL_DATADIR}/idmpc/models")

# One shared library per layer (docs/layers.md). Each links only the layers below it, and
# every library is linked with --no-undefined, so a call into a higher layer fails to link.
function(idmpc_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(t idmpc_${name})
  add_library(${t} SHARED ${L_SOURCES})
  add_library(idmpc::${name} ALIAS ${t})
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} idmpc_warnings)
  target_link_options(${t} PRIVATE -Wl,--no-undefined)
  if(IDMPC_SANITIZE)
    target_compile_options(${t} INTERFACE ${IDMPC_SANITIZE_FLAGS})
    target_link_options(${t} INTERFACE ${IDMPC_SANITIZE_FLAGS})
  endif()
  if(IDMPC_NATIVE)
    # PUBLIC: Eigen's alignment (and so the ABI of every type holding Eigen members) follows
    # the instruction set, so code that links idmpc must be compiled for the same one.
    target_compile_options(${t} PUBLIC -march=native)
  endif()
  set_target_properties(${t} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    # Relative: the installed libraries find each other from any prefix, even a moved one.
    INSTALL_RPATH "$ORIGIN")
  set_property(GLOBAL APPEND PROPERTY IDMPC_LAYER_TARGETS ${t})
endfunction()

# spatial/ and rbd/: spatial algebra, Lie groups, models, dynamics and their derivatives.
idmpc_layer(rbd
  SOURCES
    src/spatial/lie.cpp
    src/rbd/model.cpp
    src/rbd/data.cpp
    src/rbd/kinematics.cpp
    src/rbd/rnea.cpp
    src/rbd/aba.cpp
    src/rbd/crba.cpp
    src/rbd/minv.cpp
    src/rbd/configuration.cpp
    src/rbd/urdf.cpp
    src/rbd/urdf_structure.cpp
    src/rbd/urdf_checks.cpp
    src/rbd/srdf.cpp
    src/rbd/xml_scan.cpp
    src/rbd/reduced_model.cpp
    src/rbd/yaml_document.cpp
    src/rbd/robot_file.cpp
    src/rbd/builders.cpp
    src/rbd/rnea_derivatives.cpp
    src/rbd/aba_derivatives.cpp
    src/rbd/frame_derivatives.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML PkgConfig::CONSOLE_BRIDGE yaml-cpp)
target_compile_definitions(idmpc_rbd PRIVATE
  IDMPC_SOURCE_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  IDMPC_INSTALL_MODEL_DIR="${IDMPC_INSTALL_MODEL_DIR}")
# ocp/: costs, contacts and the two formulations, each giving F(U, x, t).
idmpc_layer(ocp
  SOURCES src/ocp/reference.cpp src/ocp/residuals.cpp src/ocp/frame_residuals.cpp src/ocp/cost.cpp src/ocp/contact_schedule.cpp
          src/ocp/horizon.cpp src/ocp/inverse_dynamics_stage.cpp src/ocp/forward_dynamics_stage.cpp src/ocp/inverse_dynamics_ocp.cpp
          src/ocp/forward_dynamics_ocp.cpp src/ocp/stage_linearization.cpp src/ocp/stage_touchdown.cpp src/ocp/gait.cpp
          src/ocp/multiple_shooting.cpp
          src/ocp/shooting_problem.cpp src/ocp/forward_dynamics_shooting.cpp
          src/ocp/forward_dynamics_linearization.cpp src/ocp/inequalities.cpp
          src/ocp/stage_inequalities.cpp
  PUBLIC idmpc_rbd Threads::Threads)
# solvers/: C/GMRES.
idmpc_layer(solvers SOURCES src/solvers/horizon_law.cpp src/solvers/solver_factory.cpp src/solvers/cgmres_solver.cpp src/solvers/riccati.cpp src/solvers/newton_solver.cpp src/solvers/newton_mpc.cpp PUBLIC idmpc_ocp)
# mpc/: the controller.
idmpc_layer(mpc SOURCES src/mpc/nmpc_controller.cpp PUBLIC idmpc_solvers)
# sim/: the plants (a leaf beside the optimal-control layers: it sees only rbd).
idmpc_layer(sim SOURCES src/sim/plant.cpp src/sim/rigid_body_sim.cpp src/sim/measurement.cpp PUBLIC idmpc_rbd)

# Everything that needs no optional dependency, as one target.
add_library(idmpc INTERFACE)
add_library(idmpc::idmpc ALIAS idmpc)
target_link_libraries(idmpc INTERFACE idmpc_rbd idmpc_ocp idmpc_solvers idmpc_mpc idmpc_sim)

# The Ipopt baseline of the paper (sec. 4.1), built when Ipopt is found.
option(IDMPC_WITH_IPOPT "Build the Ipopt baseline when Ipopt is found" ON)
set(IPOPT_FOUND FALSE)
if(IDMPC_WITH_IPOPT)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(IPOPT_FOUND)
  message(STATUS "idmpc: Ipopt ${IPOPT_VERSION} found; building idmpc::ipopt")
  idmpc_layer(ipopt SOURCES src/baselines/ipopt_application.cpp src/baselines/ipopt_nmpc.cpp
    src/baselines/ipopt_multiple_shooting.cpp src/baselines/ipopt_mpc.cpp PUBLIC idmpc_solvers PRIVATE PkgConfig::IPOPT)
else()
  message(STATUS "idmpc: Ipopt not used; the Ipopt baseline (swingup --solver ipopt) is skipped")
endif()

# The MuJoCo plant (sim/ layer), built when MuJoCo is found.
option(IDMPC_WITH_MUJOCO "Build the MuJoCo plant when MuJoCo is found" ON)
set(mujoco_FOUND FALSE)
if(IDMPC_WITH_MUJOCO)
  find_package(mujoco QUIET)
endif()
if(mujoco_FOUND)
  message(STATUS "idmpc: MuJoCo ${mujoco_VERSION} found; building idmpc::mujoco")
  # PUBLIC: a user of MujocoSim may work on its mjModel/mjData with MuJoCo's own API.
  idmpc_layer(mujoco SOURCES src/sim/mujoco_sim.cpp src/sim/mujoco_offscreen.cpp src/sim/mujoco_render.cpp
    src/sim/mujoco_video.cpp src/sim/mjcf_generator.cpp
    PUBLIC idmpc_sim mujoco::mujoco)
  # Headless PNG snapshots (renderMujocoPng) and videos (MujocoVideoWriter) need OSMesa;
  # without it the snapshots return false and a video is an idmpc::Error.
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    target_link_libraries(idmpc_mujoco PRIVATE PkgConfig::OSMESA)
    set_source_files_properties(src/sim/mujoco_offscreen.cpp src/sim/mujoco_render.cpp
      PROPERTIES COMPILE_DEFINITIONS IDMPC_HAVE_OSMESA=1)
  else()
    message(STATUS "idmpc: OSMesa not found; renderMujocoPng and the videos are disabled")
  endif()
else()
  message(STATUS "idmpc: MuJoCo not used; the twist experiment and the MuJoCo tests are skipped")
endif()

# experiments/: the paper's three experiments as library code (closed loops, summaries).
find_package(nlohmann_json 3 REQUIRED)
idmpc_layer(experiments
  SOURCES src/experiments/statistics.cpp src/experiments/closed_loop.cpp src/experiments/settings_checks.cpp src/experiments/chain_problem.cpp
          src/experiments/swingup_experiment.cpp src/experiments/sweep_experiment.cpp
          src/experiments/twist_experiment.cpp src/experiments/twist_problem.cpp src/experiments/walk_output.cpp src/experiments/settings_tables.cpp
          src/experiments/solver_choice.cpp
          src/experiments/video_recording.cpp
          src/experiments/walk_experiment.cpp
          src/experiments/output_file.cpp
  PUBLIC idmpc_mpc idmpc_sim
  PRIVATE nlohmann_json::nlohmann_json)
if(TARGET idmpc_mujoco)
  target_link_libraries(idmpc_experiments PUBLIC idmpc_mujoco)
  target_compile_definitions(idmpc_experiments PUBLIC IDMPC_HAVE_MUJOCO=1)
endif()
if(TARGET idmpc_ipopt)
  target_link_libraries(idmpc_experiments PUBLIC idmpc_ipopt)
  target_compile_definitions(idmpc_experiments PUBLIC IDMPC_HAVE_IPOPT=1)
endif()

if(IDMPC_BUILD_APPS)
  find_package(CLI11 REQUIRED CONFIG)
  add_subdirectory(apps)
endif()
# python/: the Python bindings (pybind11), when pybind11 is found.
option(IDMPC_BUILD_PYTHON "Build the Python module idmpc (needs pybind11-dev)" ON)
if(IDMPC_BUILD_PYTHON)
  # The interpreter the module is for: Debian's (numpy, pytest), not whichever python3 PATH
  # finds first; -DPython_EXECUTABLE=... picks another.
  if(NOT DEFINED Python_EXECUTABLE)
    set(Python_EXECUTABLE ${IDMPC_PLOT_PYTHON})
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "idmpc: pybind11 not found; the Python module is not built")
  endif()
endif()
if(IDMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IDMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(IDMPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# libFuzzer harnesses of the URDF loader and the YAML settings reader (clang only).
option(IDMPC_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang++)" OFF)
if(IDMPC_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# Installation: headers, the library, models, and an idmpcConfig.cmake for find_package(idmpc).
install(DIRECTORY include/idmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
get_property(IDMPC_LAYER_TARGETS GLOBAL PROPERTY IDMPC_LAYER_TARGETS)
install(TARGETS idmpc ${IDMPC_LAYER_TARGETS} EXPORT idmpcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/idmpc/models)
install(EXPORT idmpcTargets NAMESPACE idmpc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
include(CMakePackageConfigHelpers)
if(TARGET idmpc_mujoco)
  set(IDMPC_HAVE_MUJOCO_PACKAGE TRUE)
else()
  set(IDMPC_HAVE_MUJOCO_PACKAGE FALSE)
endif()
if(TARGET idmpc_ipopt)
  set(IDMPC_HAVE_IPOPT_PACKAGE TRUE)
else()
  set(IDMPC_HAVE_IPOPT_PACKAGE FALSE)
endif()
configure_package_config_file(cmake/idmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/idmpcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
