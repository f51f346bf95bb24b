#include "rall/tools/provenance.hpp"

#include <openssl/evp.h>

#include <array>
#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

#ifndef RALL_VERSION
#define RALL_VERSION "0.0.0"
#endif

namespace rall::tools {

namespace {
std::string g_command_line = "rall";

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

const char* build_commit();  // generated at build time (cmake/write_build_commit.cmake)

std::string git_commit() {
  return build_commit();
}

std::string version_line() {
  return std::string("rall ") + RALL_VERSION + " (commit " + build_commit() + ")";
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

std::string provenance_path(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  if (ec) return path.generic_string();
  const std::filesystem::path rel = std::filesystem::proximate(path, cwd, ec);
  return ec || rel.empty() ? path.generic_string() : rel.generic_string();
}

nlohmann::json make_provenance(const std::vector<std::filesystem::path>& inputs,
                               const std::string& radar_source) {
  nlohmann::json hashes = nlohmann::json::object();
  for (const auto& path : inputs) hashes[provenance_path(path)] = sha256_file(path);
  return {{"version", RALL_VERSION},         {"git_commit", git_commit()},
          {"command", command_line()},       {"inputs", hashes},
          {"created_utc", utc_timestamp()},  {"radar_source", radar_source},
          {"machine", machine_description()}};
}

}  // namespace rall::tools
