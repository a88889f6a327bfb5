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

# The tests (pytest, Debian's python3-pytest), one CTest test a file, labelled python. The
# top-level CMakeLists leaves the module, and so these, out of a sanitized build.
if(FINDPATH_BUILD_TESTS)
  set(_tests
    "api|test_api.py|scenarios load, edit and round-trip, every layout generates, help explains"
    "bits|test_bits.py|simulate and validate give the CLI's trajectory bits and report.json"
    "errors|test_errors.py|every error names its file and field with the CLI's message"
    "interrupt|test_interrupt.py|Ctrl-C raises KeyboardInterrupt within a fraction of a second"
    "memory|test_memory.py|a 10,000-object trajectory is viewed, not copied"
    "examples|test_examples.py|the examples run and draw their figures"
    "install|test_install.py|cmake --install and pip install . give an importable package")
  foreach(t ${_tests})
    string(REPLACE "|" ";" t "${t}")
    list(GET t 1 file)
    list(GET t 2 what)
    set(name "python: ${what}")
    add_test(NAME "${name}"
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
        ${CMAKE_CURRENT_SOURCE_DIR}/tests/${file})
    set_tests_properties("${name}" PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FINDPATH_EXE=$<TARGET_FILE:findpath>;FINDPATH_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
