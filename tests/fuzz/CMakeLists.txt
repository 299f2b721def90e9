# libFuzzer harnesses (README, "Tests"), built with -DIDMPC_FUZZ=ON and clang++ in a build
# tree of their own. The idmpc sources a harness needs are compiled into it with coverage
# instrumentation and ASan + UBSan; the Debian libraries (tinyxml, urdfdom, yaml-cpp) are
# used as they are. Each harness also gets a bounded ctest run (label fuzz).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IDMPC_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(IDMPC_FUZZ_SECONDS 30 CACHE STRING "Length of each harness's ctest run [s]")
set(instrument -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -O1)

# The rbd layer's sources, instrumented (the shared idmpc_rbd is not built in this tree).
get_target_property(rbd_sources idmpc_rbd SOURCES)
list(TRANSFORM rbd_sources PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(idmpc_fuzz_rbd STATIC ${rbd_sources})
target_include_directories(idmpc_fuzz_rbd PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(idmpc_fuzz_rbd PUBLIC ${instrument} $<$<BOOL:${IDMPC_NATIVE}>:-march=native>)
target_compile_definitions(idmpc_fuzz_rbd PRIVATE
  IDMPC_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models" IDMPC_INSTALL_MODEL_DIR="${IDMPC_INSTALL_MODEL_DIR}")
target_link_libraries(idmpc_fuzz_rbd PUBLIC Eigen3::Eigen PkgConfig::URDFDOM PkgConfig::TINYXML
  PkgConfig::CONSOLE_BRIDGE yaml-cpp)

add_custom_target(idmpc_fuzzers)
function(idmpc_add_fuzzer name corpus)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE idmpc_warnings)
  target_compile_options(${name} PRIVATE ${instrument})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(idmpc_fuzzers ${name})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}>
            -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}-run -DSECONDS=${IDMPC_FUZZ_SECONDS}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

idmpc_add_fuzzer(fuzz_urdf urdf fuzz_urdf.cpp)
target_link_libraries(fuzz_urdf PRIVATE idmpc_fuzz_rbd)

# The YAML settings reader of the program (apps/options.hpp and options.cpp) on CLI11 and
# Debian's yaml-cpp.
find_package(CLI11 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
idmpc_add_fuzzer(fuzz_config yaml fuzz_config.cpp ${PROJECT_SOURCE_DIR}/apps/options.cpp
  ${PROJECT_SOURCE_DIR}/src/rbd/yaml_document.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_config PRIVATE CLI11::CLI11 yaml-cpp)
