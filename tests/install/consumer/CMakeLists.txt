cmake_minimum_required(VERSION 3.22)
project(idmpc_consumer CXX)
find_package(idmpc REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE idmpc::idmpc)
# With MuJoCo and Ipopt in the package: a perturbed twist and an Ipopt solve, nothing but
# find_package(idmpc) (the package finds MuJoCo itself).
if(idmpc_WITH_MUJOCO AND idmpc_WITH_IPOPT)
  add_executable(perturbed_twist perturbed_twist.cpp)
  target_link_libraries(perturbed_twist PRIVATE idmpc::experiments)
endif()
