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
# The interpreter that draws the figures (Debian's, which has python3-matplotlib). It is run
# by its absolute path, never looked up in PATH; $IDMPC_PYTHON overrides it at run time.
set(IDMPC_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Absolute path of the plotting Python")

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)

add_library(idmpc_warnings INTERFACE)
target_compile_options(idmpc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-maybe-uninitialized)

set(IDMPC_INSTALL_MODEL_DIR "${CMAKE_INSTALL_FULL_DATADIR}/idmpc/models")

add_library(idmpc SHARED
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
  src/rbd/builders.cpp
  src/rbd/rnea_derivatives.cpp
  src/rbd/aba_derivatives.cpp
  src/rbd/frame_derivatives.cpp
  src/ocp/reference.cpp
  src/ocp/cost.cpp
  src/ocp/inverse_dynamics_ocp.cpp
  src/ocp/forward_dynamics_ocp.cpp
  src/solvers/cgmres_solver.cpp
  src/mpc/nmpc_controller.cpp
  src/sim/rigid_body_sim.cpp
)
add_library(idmpc::idmpc ALIAS idmpc)
if(IDMPC_NATIVE)
  # PUBLIC: Eigen's alignment (and so the ABI of every type holding Eigen members) follows
  # the instruction set, so code that links idmpc must be compiled for the same one.
  target_compile_options(idmpc PUBLIC -march=native)
endif()
target_include_directories(idmpc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(idmpc
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML PkgConfig::CONSOLE_BRIDGE idmpc_warnings)
target_compile_definitions(idmpc PRIVATE
  IDMPC_SOURCE_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  IDMPC_INSTALL_MODEL_DIR="${IDMPC_INSTALL_MODEL_DIR}")
set_target_properties(idmpc PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")

# The Ipopt baseline of the paper (sec. 4.1), built when Ipopt is found.
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
set(IDMPC_IPOPT_TARGET "")
if(IPOPT_FOUND)
  message(STATUS "idmpc: Ipopt ${IPOPT_VERSION} found; building idmpc_ipopt")
  add_library(idmpc_ipopt SHARED src/baselines/ipopt_nmpc.cpp)
  add_library(idmpc::idmpc_ipopt ALIAS idmpc_ipopt)
  target_link_libraries(idmpc_ipopt PUBLIC idmpc PRIVATE PkgConfig::IPOPT idmpc_warnings)
  set_target_properties(idmpc_ipopt PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(IDMPC_IPOPT_TARGET idmpc_ipopt)
else()
  message(STATUS "idmpc: Ipopt not found; the Ipopt baseline is skipped")
endif()

find_package(mujoco QUIET)
if(mujoco_FOUND)
  message(STATUS "idmpc: MuJoCo ${mujoco_VERSION} found; building idmpc_mujoco")
  # The MuJoCo plant, a leaf library beside idmpc (sim/ layer).
  add_library(idmpc_mujoco SHARED src/sim/mujoco_sim.cpp src/sim/mujoco_render.cpp)
  add_library(idmpc::idmpc_mujoco ALIAS idmpc_mujoco)
  target_link_libraries(idmpc_mujoco PUBLIC idmpc PRIVATE mujoco::mujoco idmpc_warnings)
  # Headless PNG snapshots (renderMujocoPng) need OSMesa; without it they return false.
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    target_link_libraries(idmpc_mujoco PRIVATE PkgConfig::OSMESA)
    set_source_files_properties(src/sim/mujoco_render.cpp PROPERTIES COMPILE_DEFINITIONS IDMPC_HAVE_OSMESA=1)
  else()
    message(STATUS "idmpc: OSMesa not found; renderMujocoPng is disabled")
  endif()
  set_target_properties(idmpc_mujoco PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(IDMPC_MUJOCO_TARGET idmpc_mujoco)
else()
  message(STATUS "idmpc: MuJoCo not found; its tests and benchmarks are skipped")
endif()

if(IDMPC_BUILD_APPS)
  find_package(CLI11 REQUIRED CONFIG)
  add_subdirectory(apps)
endif()
if(IDMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IDMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installation: headers, the library, models, and an idmpcConfig.cmake for find_package(idmpc).
install(DIRECTORY include/idmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS idmpc ${IDMPC_IPOPT_TARGET} ${IDMPC_MUJOCO_TARGET} EXPORT idmpcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/idmpc/models)
install(EXPORT idmpcTargets NAMESPACE idmpc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/idmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/idmpcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/idmpcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idmpc)
