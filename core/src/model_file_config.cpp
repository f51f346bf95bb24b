#include <stdexcept>

#include "rall/core/model_config.hpp"
#include "rall/core/safetensors.hpp"

namespace rall::core {

ModelConfig model_file_config(const std::filesystem::path& model) {
  const SafetensorsFile file = read_safetensors(model);
  const auto it = file.metadata.find("config");
  if (it == file.metadata.end())
    throw std::invalid_argument(model.string() +
                                ": no config in its metadata (not a model file written by rall "
                                "train); pass --preset");
  return config_from_json(nlohmann::json::parse(it->second), model.string() + " metadata");
}

}  // namespace rall::core
