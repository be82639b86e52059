// gabortrace: one executable, one subcommand per job.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "app/commands.h"

#ifndef GABORTRACE_VERSION
#error "GABORTRACE_VERSION is set by src/app/CMakeLists.txt"
#endif

int main(int argc, char** argv) {
  CLI::App app{"gabortrace - an offline path tracer for procedural Gabor noise"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gabortrace " GABORTRACE_VERSION);
  gt::app::addNoiseCommand(app);
  gt::app::addRenderCommand(app);
  gt::app::addStudyCommand(app);
  gt::app::addPointsCommand(app);
  gt::app::addAssembleCommand(app);
  gt::app::addDesignCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const gt::app::CommandExit& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return e.status();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
