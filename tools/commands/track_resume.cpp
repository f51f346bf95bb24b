#include "commands/track_resume.hpp"

#include <iostream>

#include "rall/base/input_error.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

TrackResume::TrackResume(const fs::path& out, bool resume, nlohmann::json fingerprint)
    : path_(out / "track_checkpoint.cbor"), fingerprint_(std::move(fingerprint)) {
  if (!fs::exists(path_)) {
    if (resume) std::cerr << "rall track: no checkpoint in " << out.string() << ", starting anew\n";
    return;
  }
  if (!resume)
    base::throw_input_error(path_.string(), 0,
                            "a killed run's checkpoint: pass --resume to continue it, or remove "
                            "it (or use another --out) to start again");
  core::TrackCheckpoint c = core::read_track_checkpoint(path_);
  if (c.run != fingerprint_)
    base::throw_input_error(
        path_.string(), 0, "made by another run: " + c.run.dump() + ", not " + fingerprint_.dump());
  std::cerr << "rall track: resuming at frame " << c.next_frame << " from " << path_.string()
            << "\n";
  checkpoint_ = std::move(c);
}

std::function<void(const core::TrackCheckpoint&)> TrackResume::writer() const {
  return [path = path_, fingerprint = fingerprint_](const core::TrackCheckpoint& c) {
    core::TrackCheckpoint stamped = c;
    stamped.run = fingerprint;
    core::write_track_checkpoint(path, stamped);
  };
}

void TrackResume::finished() const {
  fs::remove(path_);
}

}  // namespace rall::tools
