# The Python bindings (docs/python.md): module omniwbc for Debian's
# /usr/bin/python3, built into build/python/omniwbc (PYTHONPATH=build/python)
# and installed (component python) into the interpreter's dist-packages.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(omniwbc_python MODULE
  src/module.cpp src/bind_model.cpp src/bind_control.cpp src/bind_safety.cpp src/bind_sim.cpp)
set(OMNIWBC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/omniwbc)
set_target_properties(omniwbc_python PROPERTIES OUTPUT_NAME _omniwbc LIBRARY_OUTPUT_DIRECTORY ${OMNIWBC_PYTHON_PACKAGE_DIR})
target_link_libraries(omniwbc_python PRIVATE omniwbc_core omniwbc_io)
if(OMNIWBC_WITH_MUJOCO)
  target_link_libraries(omniwbc_python PRIVATE omniwbc_mujoco)
endif()
target_compile_options(omniwbc_python PRIVATE -Wall -Wextra)

# The pure-Python part of the package and the type stubs, next to the module.
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(omniwbc/${f} ${OMNIWBC_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Debian's interpreters look in /usr/lib/python3/dist-packages (prefix /usr) and
# /usr/local/lib/python3.X/dist-packages (prefix /usr/local, the default).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_pydir lib/python3/dist-packages)
else()
  set(_pydir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(OMNIWBC_PYTHON_INSTALL_DIR ${_pydir} CACHE STRING "Where `cmake --install` puts the omniwbc package (relative to the prefix)")
install(TARGETS omniwbc_python LIBRARY DESTINATION ${OMNIWBC_PYTHON_INSTALL_DIR}/omniwbc COMPONENT python)
install(FILES omniwbc/__init__.py omniwbc/__init__.pyi omniwbc/py.typed
  DESTINATION ${OMNIWBC_PYTHON_INSTALL_DIR}/omniwbc COMPONENT python)

if(OMNIWBC_BUILD_TESTS)
  # The library called from C++ for the same states (python/tests/test_reference.py).
  add_executable(omniwbc_python_reference tests/reference.cpp)
  target_link_libraries(omniwbc_python_reference PRIVATE omniwbc_core omniwbc_io nlohmann_json::nlohmann_json)
  add_dependencies(omniwbc_python omniwbc_python_reference)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OMNIWBC_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMNIWBC_CLI=$<TARGET_FILE:omniwbc_cli>;OMNIWBC_PYTHON_REFERENCE=$<TARGET_FILE:omniwbc_python_reference>")
endif()

if(OMNIWBC_BUILD_TESTS)
  # The examples run as they are documented (docs/python.md), writing their plots to a scratch folder.
  foreach(example run_demo tuning)
    add_test(NAME python.example_${example}
      COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
              ${CMAKE_CURRENT_BINARY_DIR}/example_${example}.png)
    set_tests_properties(python.example_${example} PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mpl")
  endforeach()
endif()
