# Installs idmpc into a scratch prefix and builds a small consumer with find_package(idmpc).
set(prefix ${BUILD_DIR}/install-check/prefix)
set(consumer_build ${BUILD_DIR}/install-check/consumer)
file(REMOVE_RECURSE ${BUILD_DIR}/install-check)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(f include/idmpc/rbd/rnea.hpp lib/cmake/idmpc/idmpcConfig.cmake share/idmpc/models/anymal/anymal.urdf)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${consumer_build}
                -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCONSUMER_TWIST=${WITH_MUJOCO_AND_IPOPT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer_build}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${consumer_build}/consumer ${prefix}/share/idmpc/models/anymal/anymal.urdf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer run failed:\n${out}\n${err}")
endif()
message(STATUS "consumer: ${out}")

# With MuJoCo and Ipopt: the user's perturbed twist (MujocoSim, the perturbation API, the
# twist's builders) and an IpoptNmpc solve, found through find_package(idmpc) alone.
if(WITH_MUJOCO_AND_IPOPT)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=IDMPC_MODEL_DIR ${consumer_build}/perturbed_twist
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "perturbed_twist failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "perturbed_twist: ${out}")
endif()

# The installed program runs from its prefix, and still after the prefix is moved (relative
# RPATH; models and plotting scripts found beside the binary), with no help from the
# environment or the source tree's paths.
set(moved ${BUILD_DIR}/install-check/moved)
file(RENAME ${prefix} ${moved})
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=IDMPC_MODEL_DIR ${moved}/bin/idmpc info anymal
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${out}" "model directory ${moved}/" found)
if(NOT rc EQUAL 0 OR found EQUAL -1)
  message(FATAL_ERROR "installed idmpc info anymal did not use the moved prefix's models (${rc}):\n${out}\n${err}")
endif()
foreach(args "swingup;--duration;0.005;--out;${BUILD_DIR}/install-check/run")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=IDMPC_MODEL_DIR --unset=IDMPC_TOOLS_DIR
                  --unset=LD_LIBRARY_PATH ${moved}/bin/idmpc ${args}
                  WORKING_DIRECTORY ${BUILD_DIR}/install-check
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed idmpc ${args} failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()
if(NOT EXISTS ${BUILD_DIR}/install-check/run/swingup.png)
  message(FATAL_ERROR "installed idmpc swingup drew no swingup.png:\n${err}")
endif()
message(STATUS "installed idmpc ran from a moved prefix")

# The Python module that `cmake --install` put under the prefix imports from the moved prefix
# with only PYTHONPATH set (its RPATH finds the libraries, the libraries the models).
if(PYTHON_PACKAGE_DIR)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=IDMPC_MODEL_DIR --unset=LD_LIBRARY_PATH
                  PYTHONPATH=${moved}/${PYTHON_PACKAGE_DIR}/..
                  ${PYTHON} -c "import idmpc; m = idmpc.load_model('anymal'); print(idmpc.__version__, m.nv, idmpc.model_directory())"
                  WORKING_DIRECTORY ${BUILD_DIR}/install-check
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${out}" "${moved}/" found)
  if(NOT rc EQUAL 0 OR found EQUAL -1)
    message(FATAL_ERROR "the installed Python module failed from the moved prefix (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "installed Python module: ${out}")
endif()
