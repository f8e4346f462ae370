# The Python module `mfstudy` (docs/python.md), built where pybind11 and
# Debian's Python headers are found: build/python/mfstudy holds the package
# (its Python half copied, its compiled half _mfstudy built there), so
# PYTHONPATH=build/python imports it. Debian's interpreter is named
# explicitly: another python3 may come first on PATH without Debian's
# packages.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "mfstudy: the Python module is not built (install pybind11-dev "
                 "and python3-dev, as scripts/deps.sh does)")
  set(MFSTUDY_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(MFSTUDY_PYTHON_MODULE ON PARENT_SCOPE)
set(MFSTUDY_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(MFSTUDY_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

pybind11_add_module(_mfstudy mfstudy_module.cc)
target_include_directories(_mfstudy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_mfstudy PRIVATE mfstudy_app mfstudy_run mfstudy_identify)
set_target_properties(_mfstudy PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                          ${CMAKE_BINARY_DIR}/python/mfstudy)
# The Python half, copied whenever it changes, so the build tree imports as is.
set(python_half ${CMAKE_BINARY_DIR}/python/mfstudy/__init__.py)
add_custom_command(OUTPUT ${python_half}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/mfstudy/__init__.py
          ${python_half}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mfstudy/__init__.py)
add_custom_target(mfstudy_python ALL DEPENDS ${python_half})
add_dependencies(_mfstudy mfstudy_python)

# `cmake --install build --component python [--prefix P]`: the package into
# P/lib/python3.X/dist-packages, on Debian's module path for /usr/local.
set(MFSTUDY_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python package, under the prefix")
install(TARGETS _mfstudy LIBRARY DESTINATION ${MFSTUDY_PYTHON_INSTALL_DIR}/mfstudy
        COMPONENT python)
install(FILES mfstudy/__init__.py DESTINATION ${MFSTUDY_PYTHON_INSTALL_DIR}/mfstudy
        COMPONENT python)
