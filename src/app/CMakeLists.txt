# The command-line app: argument parsing (CLI11) and the subcommands.
add_library(gt_app STATIC
  cli_parse.cpp
  noise_image.cpp
  noise_command.cpp
  render_command.cpp
  render_window.cpp
  interrupt.cpp
  render_outputs.cpp
  memory_budget.cpp
  assemble_command.cpp
  study_command.cpp
  study_flip.cpp
  study_modes.cpp
  study_spectra.cpp
  study_textures.cpp
  study_images.cpp
  points_command.cpp
  design_api.cpp
  design_server.cpp
  design_command.cpp
)
target_link_libraries(gt_app PUBLIC gt_noise gt_config gt_imageio gt_texture gt_render gt_scene CLI11::CLI11 TBB::tbb
                      PkgConfig::HTTPLIB)

# The design tool's web page: copied beside the executable (found there at run time);
# the source directory is the fallback for a binary moved elsewhere.
set(GT_DESIGN_WEB_FILES index.html design.js design.css)
set(_web_outputs)
foreach(_f IN LISTS GT_DESIGN_WEB_FILES)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/design_web/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/design_web/${_f}
            ${CMAKE_CURRENT_BINARY_DIR}/design_web/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/design_web/${_f}
    COMMENT "design page: ${_f}")
  list(APPEND _web_outputs ${CMAKE_CURRENT_BINARY_DIR}/design_web/${_f})
endforeach()
add_custom_target(gt_design_web ALL DEPENDS ${_web_outputs})
# The filtering study's FLIP helper: the script in the source tree, run by the venv's python.
set_source_files_properties(study_flip.cpp PROPERTIES COMPILE_DEFINITIONS
  "GABORTRACE_FLIP_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/flip_score.py\";GABORTRACE_VENV_PYTHON=\"${PROJECT_SOURCE_DIR}/.venv/bin/python\"")
set_source_files_properties(design_command.cpp PROPERTIES
  COMPILE_DEFINITIONS "GABORTRACE_DESIGN_WEB_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/design_web\"")

add_executable(gabortrace main.cpp)
set_source_files_properties(main.cpp PROPERTIES COMPILE_DEFINITIONS GABORTRACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(gabortrace PRIVATE gt_app)
add_dependencies(gabortrace gt_design_web)
