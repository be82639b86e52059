#include "imageio/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "imageio/image.h"

namespace fs = std::filesystem;

namespace gt::io {
namespace {

// Temporaries being written, for removeTemporariesInFlight(). A slot's state is 0 free,
// 1 claimed (its path being written or cleared), 2 ready: the handler reads ready
// paths only, so it never sees half a path. Writes beyond kSlots at once are not
// registered (still atomic, only not cleaned up on a second signal).
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
char inFlightPaths[kSlots][kPathMax];
std::atomic<int> inFlightState[kSlots];

int registerTemporary(const std::string& temp) {
  if (temp.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!inFlightState[i].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(inFlightPaths[i], temp.c_str(), temp.size() + 1);
    inFlightState[i].store(2);
    return i;
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot < 0) return;
  inFlightState[slot].store(1);
  inFlightState[slot].store(0);
}

}  // namespace

void removeTemporariesInFlight() noexcept {
  for (int i = 0; i < kSlots; ++i)
    if (inFlightState[i].load() == 2) ::unlink(inFlightPaths[i]);
}

std::string temporarySibling(const std::string& path) {
  // The counter keeps concurrent writers in one process (threads) apart; the pid, processes.
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string name = "." + p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++) + p.extension().string();
  return (p.parent_path() / name).string();
}

void requireParentDirectory(const std::string& path) {
  if (path.empty()) throw IoError("cannot write '': empty file name");
  const fs::path p(path);
  if (p.filename().empty() || p.filename() == "." || p.filename() == "..")
    throw IoError("cannot write '" + path + "': not a file name");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError("cannot write '" + path + "': directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(p, ec)) throw IoError("cannot write '" + path + "': it is a directory");
}

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  requireParentDirectory(path);
  const std::string temp = temporarySibling(path);
  const int slot = registerTemporary(temp);
  struct Unregister {
    int slot;
    ~Unregister() { unregisterTemporary(slot); }
  } unregister{slot};
  auto removeTemp = [&] {
    std::error_code ignored;
    fs::remove(temp, ignored);
  };
  try {
    write(temp);
  } catch (const IoError&) {
    removeTemp();
    throw;
  } catch (const std::exception& e) {
    removeTemp();
    throw IoError("cannot write '" + path + "': " + e.what());
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    removeTemp();
    throw IoError("cannot write '" + path + "': rename failed: " + ec.message());
  }
}

void writeTextFile(const std::string& path, const std::string& contents) {
  writeAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot write '" + path + "': cannot create a temporary file");
    out.write(contents.data(), std::streamsize(contents.size()));
    out.flush();
    if (!out) throw IoError("cannot write '" + path + "': write failed");
  });
}

}  // namespace gt::io
