# The Python module's tests (pytest), under Debian's interpreter: the one the module is
# built for and the one install-deps.sh gives numpy, pytest and OpenImageIO's module.
find_program(GT_PYTHON3_FOR_MODULE python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME python_module
  COMMAND ${GT_PYTHON3_FOR_MODULE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:gabortrace_python>;GABORTRACE_BIN=$<TARGET_FILE:gabortrace>;GABORTRACE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 300)
