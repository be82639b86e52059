// Subcommands of the one `gabortrace` executable. Each add*Command registers its
// options and a callback on the CLI11 app; a callback reports failure by throwing
// gt::app::CommandError (printed as "error: ..." with exit code 1).
#pragma once
#include <stdexcept>

namespace CLI { class App; }

namespace gt::app {

class CommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void addNoiseCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addStudyCommand(CLI::App& app);
void addPointsCommand(CLI::App& app);
void addDesignCommand(CLI::App& app);

}  // namespace gt::app
