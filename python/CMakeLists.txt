# python/: the Python module `idmpc` (docs/python.md), above every layer of docs/layers.md. The
# package is built in <build>/python/idmpc (PYTHONPATH=<build>/python imports it from the build
# tree) and installed either by `cmake --install` (into IDMPC_PYTHON_INSTALL_DIR under the
# prefix, beside the C++ libraries) or by `pip install .` (setup.py: the whole C++ install tree
# inside the package directory).
pybind11_add_module(idmpc_python MODULE NO_EXTRAS
  src/module.cpp src/arrays.cpp src/bind_spatial.cpp src/bind_rbd.cpp src/bind_ocp.cpp src/bind_constraints.cpp
  src/bind_solvers.cpp src/bind_sim.cpp)
set(IDMPC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/idmpc)
set_target_properties(idmpc_python PROPERTIES
  OUTPUT_NAME _idmpc
  LIBRARY_OUTPUT_DIRECTORY ${IDMPC_PYTHON_PACKAGE_DIR})
target_link_libraries(idmpc_python PRIVATE idmpc idmpc_warnings)
target_compile_definitions(idmpc_python PRIVATE IDMPC_VERSION="${PROJECT_VERSION}")
if(TARGET idmpc_mujoco)
  target_link_libraries(idmpc_python PRIVATE idmpc_mujoco)
  target_compile_definitions(idmpc_python PRIVATE IDMPC_HAVE_MUJOCO=1)
endif()
configure_file(idmpc/__init__.py ${IDMPC_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# Where `cmake --install` puts the package, relative to the prefix: Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages for /usr/local.
set(IDMPC_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/idmpc"
    CACHE STRING "Install directory of the Python package, relative to the prefix")
# The module finds the C++ libraries relative to itself, wherever the prefix is moved: beside the
# prefix's libraries (cmake --install), or in lib/ inside the package (setup.py's layout).
# $ORIGIN/lib first: a package of setup.py's layout must load its own libraries even where
# $ORIGIN/<to_libs> holds another install's (pip into /usr/local beside a cmake --install).
set(python_dir ${IDMPC_PYTHON_INSTALL_DIR})
if(NOT IS_ABSOLUTE "${python_dir}")
  set(python_dir ${CMAKE_INSTALL_PREFIX}/${python_dir})
endif()
file(RELATIVE_PATH to_libs ${python_dir} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(idmpc_python PROPERTIES INSTALL_RPATH "$ORIGIN/lib;$ORIGIN/${to_libs}")
install(TARGETS idmpc_python LIBRARY DESTINATION ${IDMPC_PYTHON_INSTALL_DIR})
install(FILES idmpc/__init__.py DESTINATION ${IDMPC_PYTHON_INSTALL_DIR})
