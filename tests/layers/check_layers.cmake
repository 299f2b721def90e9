# Fails when a file of one layer includes a header of a layer above it (docs/layers.md), or
# when tests or benchmarks include the command-line program's headers.
# Usage: cmake -DSOURCE_DIR=<repo> -P check_layers.cmake
set(allowed_spatial spatial util)
set(allowed_util spatial util)
set(allowed_rbd spatial util rbd)
set(allowed_ocp spatial util rbd ocp)
set(allowed_solvers spatial util rbd ocp solvers)
set(allowed_mpc spatial util rbd ocp solvers mpc)
set(allowed_sim spatial util rbd sim)
set(allowed_baselines spatial util rbd ocp solvers baselines)
set(allowed_experiments spatial util rbd ocp solvers mpc sim baselines experiments)
set(layers spatial util rbd ocp solvers mpc sim baselines experiments)

set(errors "")
set(checked 0)
foreach(layer IN LISTS layers)
  file(GLOB_RECURSE files "${SOURCE_DIR}/include/idmpc/${layer}/*" "${SOURCE_DIR}/src/${layer}/*")
  foreach(f IN LISTS files)
    math(EXPR checked "${checked} + 1")
    file(STRINGS "${f}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"idmpc/[a-z_]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[^\"]*\"idmpc/([a-z_]+)/.*$" "\\1" target "${line}")
      list(FIND allowed_${layer} "${target}" ok)
      if(ok EQUAL -1)
        string(APPEND errors "\n  ${f} (${layer}) includes ${target}/: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()

# Tests and benchmarks see the libraries only, never apps/ (the program's own code); the
# program's own tests (tests/apps/, and the fuzz harness of its settings reader in
# tests/fuzz/) are the exception.
file(GLOB app_headers RELATIVE "${SOURCE_DIR}/apps" "${SOURCE_DIR}/apps/*.hpp")
file(GLOB_RECURSE clients "${SOURCE_DIR}/tests/*.cpp" "${SOURCE_DIR}/tests/*.hpp"
     "${SOURCE_DIR}/bench/*.cpp" "${SOURCE_DIR}/bench/*.hpp")
list(FILTER clients EXCLUDE REGEX "/tests/(apps|fuzz)/")
foreach(f IN LISTS clients)
  foreach(h IN LISTS app_headers)
    file(STRINGS "${f}" hits REGEX "#[ \t]*include[ \t]*\"${h}\"")
    if(hits)
      string(APPEND errors "\n  ${f} includes the program's header ${h}")
    endif()
  endforeach()
endforeach()

if(checked LESS 40)
  message(FATAL_ERROR "check_layers: only ${checked} files under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(errors)
  message(FATAL_ERROR "an include points up the layers:${errors}")
endif()
message(STATUS "check_layers: ${checked} files, every include points down")
