// Where tests find the source tree and the gabortrace binary: an environment variable
// of that name if set, else the path baked in by tests/CMakeLists.txt.
#pragma once
#include <cstdlib>
#include <cstring>

inline const char* testEnv(const char* name) {
  if (const char* v = std::getenv(name)) return v;
  if (std::strcmp(name, "GABORTRACE_SOURCE_DIR") == 0) return GABORTRACE_SOURCE_DIR_DEFAULT;
#ifdef GABORTRACE_BIN_DEFAULT
  if (std::strcmp(name, "GABORTRACE_BIN") == 0) return GABORTRACE_BIN_DEFAULT;
#endif
  return nullptr;
}
