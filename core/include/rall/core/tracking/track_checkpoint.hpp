#pragma once
// A tracking run's whole state after frame next_frame - 1, for `rall track --resume`: the
// record so far, the tracker's filters and the odometry's local map. Kept as CBOR, whose
// doubles keep all their bits, so a resumed run repeats an uninterrupted one exactly.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "rall/core/tracking/track_record.hpp"

namespace rall::core {

struct TrackCheckpoint {
  int next_frame = 0;       // the first frame not yet tracked
  TrackRecord record;       // frames [first_frame, next_frame)
  nlohmann::json tracker;   // PoseTracker::state()
  nlohmann::json odometry;  // RadarOdometry::state() after next_frame - 1; null without ICP
  nlohmann::json run;       // what the caller needs to refuse a checkpoint of another run
};

nlohmann::json to_json(const TrackCheckpoint& checkpoint);
// Throws std::invalid_argument naming `source` and the malformed field.
TrackCheckpoint track_checkpoint_from_json(const nlohmann::json& j, const std::string& source);

// Written atomically (<path>.tmp, renamed). read_track_checkpoint throws base::InputError
// naming the file when it is not a checkpoint.
void write_track_checkpoint(const std::filesystem::path& path, const TrackCheckpoint& checkpoint);
TrackCheckpoint read_track_checkpoint(const std::filesystem::path& path);

}  // namespace rall::core
