# The Python module: `import linework` (linework/__init__.py over the compiled _linework).
# In the build tree it is build/python/linework: PYTHONPATH=build/python python3 -c 'import linework'.
# The static libraries go into the module, a shared object: position-independent code (only
# these; the tests and the command keep their flags, and their ccache entries).
set_target_properties(lw_geometry lw_lines lw_shading lw_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
# NO_EXTRAS: no LTO (its serial link warns and costs time) and no strip.
pybind11_add_module(_linework NO_EXTRAS module.cpp)
target_link_libraries(_linework PRIVATE lw_app lw_warnings)
target_compile_definitions(_linework PRIVATE LINEWORK_VERSION="${PROJECT_VERSION}")
set(_lw_python_package ${CMAKE_BINARY_DIR}/python/linework)
set_target_properties(_linework PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_lw_python_package})
configure_file(linework/__init__.py ${_lw_python_package}/__init__.py COPYONLY)

# Debian's interpreter looks in PREFIX/lib/python3.X/dist-packages for /usr and /usr/local.
set(LINEWORK_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where `cmake --install` puts the linework Python package, relative to the prefix")
install(TARGETS _linework LIBRARY DESTINATION ${LINEWORK_PYTHON_INSTALL_DIR}/linework COMPONENT python)
install(FILES linework/__init__.py DESTINATION ${LINEWORK_PYTHON_INSTALL_DIR}/linework COMPONENT python)
