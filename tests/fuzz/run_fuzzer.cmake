# One bounded libFuzzer run for ctest (tests/fuzz/CMakeLists.txt). New inputs go to a scratch
# corpus in the build tree (the seeds in the source tree are only read), and a crashing,
# hanging or leaking input is written beside it as crash-*, timeout-*, leak-* or oom-*.
# Arguments: FUZZER (the harness), SEEDS (seed corpus), WORK (scratch folder), SECONDS.
file(MAKE_DIRECTORY ${WORK}/corpus)
file(GLOB old_artifacts ${WORK}/crash-* ${WORK}/timeout-* ${WORK}/leak-* ${WORK}/oom-* ${WORK}/slow-unit-*)
if(old_artifacts)
  file(REMOVE ${old_artifacts})
endif()
# libFuzzer's report of a hanging input can itself hang (its alarm handler allocates, and the
# input it interrupts may be inside ASan's allocator, as a yaml-cpp loop was): past SECONDS
# plus two minutes the run is stopped and fails.
# The per-input limit is 10 s, not 1: instrumented, the ANYmal seed and its mutants take 30 ms
# to 0.5 s under load (the test command runs beside other builds), and a batch of ASan's
# quarantine recycling can land in one input; the hangs found so far never returned at all.
math(EXPR limit "${SECONDS} + 120")
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
          -print_final_stats=1 -artifact_prefix=${WORK}/ ${WORK}/corpus ${SEEDS}
  TIMEOUT ${limit}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK}/crash-* ${WORK}/timeout-* ${WORK}/leak-* ${WORK}/oom-*)
  message(FATAL_ERROR "${FUZZER} found a failing input (exit ${rc}): ${artifacts}")
endif()
