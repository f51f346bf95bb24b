#include "checkpoint.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rall/base/atomic_write.hpp"

namespace rall::core::training {

namespace fs = std::filesystem;

bool has_checkpoint(const fs::path& out_dir) {
  return fs::exists(out_dir / "checkpoint.json");
}

void save_checkpoint(const fs::path& out_dir, nn::RallNet& net, torch::optim::Optimizer& optimizer,
                     const CheckpointState& state) {
  nn::save_model(out_dir / "checkpoint.safetensors", net);
  const fs::path optim = out_dir / "checkpoint.optim.pt";
  base::write_atomically(optim, [&optimizer](std::ostream& out) { torch::save(optimizer, out); });
  const nlohmann::json j = {{"step", state.step},
                            {"best_validation_error", state.best_validation_error},
                            {"best_step", state.best_step},
                            {"validation_history", state.validation_history},
                            {"options", state.options},
                            {"model", "checkpoint.safetensors"},
                            {"optimizer", "checkpoint.optim.pt"}};
  base::write_text_atomically(out_dir / "checkpoint.json", j.dump(1) + "\n");
}

CheckpointState load_checkpoint(const fs::path& out_dir, nn::RallNet& net,
                                torch::optim::Optimizer& optimizer) {
  const fs::path json_path = out_dir / "checkpoint.json";
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error(json_path.string() + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(json_path.string() + ": not valid JSON: " + e.what());
  }
  CheckpointState state;
  try {
    state.step = j.at("step").get<int64_t>();
    state.best_validation_error = j.at("best_validation_error").get<double>();
    state.best_step = j.at("best_step").get<int64_t>();
    state.validation_history = j.at("validation_history");
    state.options = j.at("options");
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(json_path.string() + ": " + e.what());
  }
  nn::RallNet loaded = nn::load_model(out_dir / "checkpoint.safetensors", net->config);
  {
    torch::NoGradGuard no_grad;
    const auto from = loaded->named_parameters();
    for (auto& p : net->named_parameters()) p.value().copy_(from[p.key()]);
    const auto from_buffers = loaded->named_buffers();
    for (auto& b : net->named_buffers()) b.value().copy_(from_buffers[b.key()]);
  }
  torch::load(optimizer, (out_dir / "checkpoint.optim.pt").string());
  return state;
}

void truncate_log(const fs::path& log, int64_t step) {
  if (!fs::exists(log)) return;
  std::ifstream in(log);
  std::ostringstream kept;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      if (nlohmann::json::parse(line).at("step").get<int64_t>() <= step) kept << line << "\n";
    } catch (const nlohmann::json::exception&) {
      break;  // a line cut by a kill: everything after it is newer than the checkpoint
    }
  }
  in.close();
  base::write_text_atomically(log, kept.str());
}

}  // namespace rall::core::training
