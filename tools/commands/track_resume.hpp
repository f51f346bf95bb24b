#pragma once
// `rall track`'s side of the resume convention (tools/README.md): every --checkpoint-every
// frames the loop's state goes to OUT/track_checkpoint.cbor with the run's fingerprint (every
// option and input hash the record depends on). A rerun with --resume continues from it; one
// without refuses it, as `rall train` does, so a killed run's work is never dropped silently.
#include <filesystem>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include "rall/core/tracking/track_checkpoint.hpp"

namespace rall::tools {

class TrackResume {
 public:
  // Throws base::InputError when OUT holds a checkpoint and `resume` is false, or when the
  // checkpoint was made by a run with another fingerprint.
  TrackResume(const std::filesystem::path& out, bool resume, nlohmann::json fingerprint);

  const core::TrackCheckpoint* checkpoint() const { return checkpoint_ ? &*checkpoint_ : nullptr; }
  // Writes each checkpoint the loop hands over, stamped with the fingerprint.
  std::function<void(const core::TrackCheckpoint&)> writer() const;
  // The outputs are complete: the checkpoint goes.
  void finished() const;

 private:
  std::filesystem::path path_;
  nlohmann::json fingerprint_;
  std::optional<core::TrackCheckpoint> checkpoint_;
};

}  // namespace rall::tools
