#include "app/memory_budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "app/cli_parse.h"
#include "app/commands.h"

namespace gt::app {

uint64_t physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? uint64_t(pages) * uint64_t(size) : 0;
}

uint64_t parseMemoryBudget(const std::string& flag, const std::string& text) {
  if (text.empty()) {
    const uint64_t ram = physicalMemoryBytes();
    return ram > 0 ? ram / 2 : uint64_t(4) << 30;
  }
  std::string number = text;
  double scale = 1;
  const char unit = char(std::toupper(static_cast<unsigned char>(text.back())));
  const std::string units = "KMGT";
  if (const std::size_t u = units.find(unit); u != std::string::npos) {
    number.pop_back();
    scale = std::pow(1024.0, double(u + 1));
  }
  const double v = parseReal(flag, number) * scale;
  if (!(v >= 1 << 20) || v > 1e18)
    throw CommandError(flag + ": expected a size such as 512M or 16G (at least 1M), got '" + text + "'");
  return uint64_t(v);
}

std::string formatBytes(double bytes) {
  char buf[32];
  if (bytes >= double(uint64_t(1) << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(uint64_t(1) << 30));
  else std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / double(1 << 20));
  return buf;
}

void requireMemory(double needed, uint64_t budget, const std::string& what, const std::string& hint) {
  if (needed <= double(budget)) return;
  const uint64_t ram = physicalMemoryBytes();
  throw CommandError(what + " needs " + formatBytes(needed) + ", more than --max-memory " + formatBytes(double(budget)) +
                     (ram > 0 ? " (this machine has " + formatBytes(double(ram)) + ")" : std::string()) + "; " + hint);
}

}  // namespace gt::app
