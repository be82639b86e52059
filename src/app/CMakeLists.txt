# The command-line app: argument parsing (CLI11) and the subcommands.
add_library(gt_app STATIC
  cli_parse.cpp
  noise_command.cpp
  render_command.cpp
  render_window.cpp
  interrupt.cpp
  render_outputs.cpp
  memory_budget.cpp
  assemble_command.cpp
  study_command.cpp
  points_command.cpp
)
target_link_libraries(gt_app PUBLIC gt_noise gt_config gt_imageio gt_texture gt_render gt_scene CLI11::CLI11 TBB::tbb)

add_executable(gabortrace main.cpp)
target_link_libraries(gabortrace PRIVATE gt_app)
