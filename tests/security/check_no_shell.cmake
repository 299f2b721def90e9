# Fails when any source file in src/, apps/ or include/ calls a shell or a PATH-searching exec:
# every child process is started by apps/process.cpp with an argument vector.
# Usage: cmake -DSOURCE_DIR=<repo> -P check_no_shell.cmake
file(GLOB_RECURSE files "${SOURCE_DIR}/src/*" "${SOURCE_DIR}/apps/*" "${SOURCE_DIR}/include/*")
set(patterns
  "std::system"
  "(^|[^A-Za-z0-9_])system[ \t]*\\("
  "popen[ \t]*\\("
  "/bin/sh"
  "/bin/bash"
  "exec[lv]p[e]?[ \t]*\\("
  "posix_spawnp[ \t]*\\("
  "wordexp")
set(found "")
foreach(f IN LISTS files)
  file(STRINGS "${f}" lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    foreach(p IN LISTS patterns)
      if(line MATCHES "${p}")
        string(APPEND found "\n  ${f}:${n}: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
list(LENGTH files count)
if(count LESS 10)
  message(FATAL_ERROR "check_no_shell: only ${count} files under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(found)
  message(FATAL_ERROR "a shell or a PATH-searching exec is used:${found}")
endif()
message(STATUS "check_no_shell: ${count} files, no shell")
