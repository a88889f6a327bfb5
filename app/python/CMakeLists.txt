# The Python module findpath: a front end like the CLI, over the same pipeline
# (findpath_pipeline). The package is assembled in BUILD/python/findpath (import it with
# PYTHONPATH=BUILD/python) and installed into PREFIX/FINDPATH_PYTHON_INSTALL_DIR.
# ranks.cpp without MPI: a sweep from Python runs in this one process.
pybind11_add_module(findpath_python MODULE NO_EXTRAS module.cpp ../findpath/ranks.cpp)
set(FINDPATH_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/findpath)
set_target_properties(findpath_python PROPERTIES OUTPUT_NAME _findpath
  LIBRARY_OUTPUT_DIRECTORY ${FINDPATH_PYTHON_PACKAGE} CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(findpath_python PRIVATE findpath_pipeline Python3::NumPy findpath_flags)
# The package's Python files beside the module (copied again whenever one changes).
set(_package_files __init__.py __init__.pyi _errors.py generate.py generate.pyi py.typed)
foreach(f ${_package_files})
  configure_file(findpath/${f} ${FINDPATH_PYTHON_PACKAGE}/${f} COPYONLY)
endforeach()

set(FINDPATH_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages" CACHE STRING
  "Where cmake --install puts the Python package findpath, relative to the prefix")
install(TARGETS findpath_python LIBRARY DESTINATION ${FINDPATH_PYTHON_INSTALL_DIR}/findpath)
list(TRANSFORM _package_files PREPEND findpath/)
install(FILES ${_package_files} DESTINATION ${FINDPATH_PYTHON_INSTALL_DIR}/findpath)

# Its tests: tests/CMakeLists.txt (label python).
