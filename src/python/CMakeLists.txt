# `import gabortrace` (pybind11): noise evaluation, analytic spectra and rendering for
# studies in Python. Built against Debian's interpreter (/usr/bin/python3), the one
# install-deps.sh gives numpy and pytest; a python3 earlier on PATH (pyenv's) would
# give a module the system's numpy cannot load.
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(gabortrace_python gabortrace_module.cpp)
set_target_properties(gabortrace_python PROPERTIES OUTPUT_NAME gabortrace)
target_link_libraries(gabortrace_python PRIVATE gt_render gt_scene gt_config gt_texture gt_noise)
