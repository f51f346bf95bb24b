#include "rall/tools/provenance.hpp"

#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

#ifndef RALL_VERSION
#define RALL_VERSION "0.0.0"
#endif
#ifndef RALL_SOURCE_DIR
#define RALL_SOURCE_DIR "."
#endif

namespace rall::tools {

namespace {
std::string g_command_line = "rall";

std::string run_and_read(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  std::array<char, 256> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) out += buffer.data();
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
  }
  return "unknown";
}

}  // namespace

nlohmann::json machine_description() {
  return {{"cpu", cpu_model()}, {"logical_cores", std::thread::hardware_concurrency()}};
}

std::string sha256_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + " to hash it");
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  EVP_DigestFinal_ex(ctx.get(), digest.data(), &length);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 0xF];
  }
  return out;
}

std::string git_commit() {
  const std::string dir = shell_quote(RALL_SOURCE_DIR);
  const std::string commit = run_and_read("git -C " + dir + " rev-parse HEAD 2>/dev/null");
  if (commit.empty()) return "unknown";
  const std::string dirty =
      run_and_read("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null");
  return dirty.empty() ? commit : commit + "-dirty";
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void set_command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += argv[i];
  }
  g_command_line = line;
}

std::string command_line() {
  return g_command_line;
}

nlohmann::json make_provenance(const std::vector<std::filesystem::path>& inputs,
                               const std::string& radar_source) {
  nlohmann::json hashes = nlohmann::json::object();
  for (const auto& path : inputs) hashes[path.string()] = sha256_file(path);
  return {{"version", RALL_VERSION},         {"git_commit", git_commit()},
          {"command", command_line()},       {"inputs", hashes},
          {"created_utc", utc_timestamp()},  {"radar_source", radar_source},
          {"machine", machine_description()}};
}

}  // namespace rall::tools
