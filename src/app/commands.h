// Subcommands of the one `gabortrace` executable. Each add*Command registers its
// options and a callback on the CLI11 app; a callback reports failure by throwing
// gt::app::CommandError (printed as "error: ..." with exit code 1).
#pragma once
#include <stdexcept>
#include <string>

namespace CLI { class App; }

namespace gt::app {

class CommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command that ends early on purpose with this exit status (130: interrupted, after
// writing what it could), its message printed as a note, not an error.
class CommandExit : public std::runtime_error {
 public:
  CommandExit(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

void addNoiseCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addStudyCommand(CLI::App& app);
void addStudyModesCommand(CLI::App& study);  // `study modes`, registered by addStudyCommand
void addStudyTexturesCommand(CLI::App& study);  // `study textures`, likewise
void addPointsCommand(CLI::App& app);
void addAssembleCommand(CLI::App& app);
void addDesignCommand(CLI::App& app);

}  // namespace gt::app
