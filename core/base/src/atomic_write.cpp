#include "rall/base/atomic_write.hpp"

#include <fstream>
#include <stdexcept>

namespace rall::base {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("write failed for " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

void write_text_atomically(const std::filesystem::path& path, const std::string& content) {
  write_atomically(path, [&content](std::ostream& out) { out << content; });
}

void copy_file_atomically(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (to.has_parent_path()) std::filesystem::create_directories(to.parent_path());
  const std::filesystem::path tmp = to.string() + ".tmp";
  std::filesystem::copy_file(from, tmp, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::rename(tmp, to);
}

}  // namespace rall::base
