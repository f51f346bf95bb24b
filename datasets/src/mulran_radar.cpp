#include "rall/datasets/mulran_radar.hpp"
#include "rall/core/png_write.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "rall/base/input_error.hpp"
#include "rall/datasets/png_file.hpp"

namespace rall::datasets {
namespace {

constexpr int kRayMetaFields = 4;  // timestamp_ns, azimuth_deg, encoder, sweep_counter

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  base::throw_input_error(path.string(), line, what);
}

int64_t stamp_from_name(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  int64_t stamp = 0;
  const auto [ptr, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), stamp);
  return ec == std::errc() && ptr == stem.data() + stem.size() ? stamp : 0;
}

// Reads comma-separated numbers of one line in order, without allocating.
class FieldReader {
 public:
  FieldReader(const char* begin, const char* end) : at_(begin), end_(end) {}

  template <typename T>
  bool next(T& value) {
    while (at_ < end_ && *at_ == ' ') ++at_;
    const auto [ptr, ec] = std::from_chars(at_, end_, value);
    if (ec != std::errc()) return false;
    at_ = ptr;
    while (at_ < end_ && *at_ == ' ') ++at_;
    if (at_ < end_ && *at_ == ',') ++at_;
    ++count_;
    return true;
  }
  // An intensity: one to three decimal digits, 0..255 (several times cheaper than from_chars
  // over the 1.3 million fields of a sweep). Anything else returns false for the slow message.
  bool next_intensity(uint8_t& value) {
    while (at_ < end_ && *at_ == ' ') ++at_;
    unsigned v = 0;
    const char* start = at_;
    while (at_ < end_ && at_ - start < 4 && static_cast<unsigned>(*at_ - '0') < 10)
      v = v * 10 + static_cast<unsigned>(*at_++ - '0');
    if (at_ == start || at_ - start > 3 || v > 255) {
      at_ = start;
      return false;
    }
    while (at_ < end_ && *at_ == ' ') ++at_;
    if (at_ < end_ && *at_ == ',') ++at_;
    ++count_;
    value = static_cast<uint8_t>(v);
    return true;
  }
  bool at_end() const { return at_ == end_; }
  int fields_read() const { return count_; }

 private:
  const char* at_;
  const char* end_;
  int count_ = 0;
};

std::string bad_line_message(const char* begin, const char* end, int bins,
                             const FieldReader& fields) {
  int count = begin == end ? 0 : 1;
  for (const char* p = begin; p < end; ++p) count += *p == ',' ? 1 : 0;
  if (count == kRayMetaFields + bins) {
    return "field " + std::to_string(fields.fields_read() + 1) + " is not a number";
  }
  return "expected " + std::to_string(kRayMetaFields + bins) +
         " comma-separated fields (timestamp_ns, azimuth_deg, encoder, sweep_counter, then " +
         std::to_string(bins) + " intensities), got " + std::to_string(count);
}

}  // namespace

core::PolarScan read_mulran_polar_png(const std::filesystem::path& png,
                                      const core::RadarSensor& sensor) {
  const cv::Mat raw = read_png(png);
  if (raw.type() != CV_8UC1) {
    fail(png, 0,
         "expected an 8-bit single-channel PNG (MulRan polar image), got " +
             std::to_string(raw.channels()) + " channel(s) of depth code " +
             std::to_string(raw.depth()));
  }
  if (raw.rows != sensor.bins || raw.cols != sensor.azimuths) {
    fail(png, 0,
         "expected " + std::to_string(sensor.bins) + " rows (range bins) x " +
             std::to_string(sensor.azimuths) + " columns (azimuths), got " +
             std::to_string(raw.rows) + " x " + std::to_string(raw.cols));
  }
  core::PolarScan scan;
  scan.stamp_ns = stamp_from_name(png);
  scan.range_res_m = sensor.range_res_m;
  scan.azimuth_ccw = sensor.azimuth_ccw;
  scan.valid.assign(raw.cols, 1);
  scan.azimuths_rad.resize(raw.cols);
  for (int i = 0; i < raw.cols; ++i) scan.azimuths_rad[i] = 2.0 * M_PI * i / raw.cols;
  cv::transpose(raw, scan.intensities);
  return scan;
}

void write_mulran_polar_png(const std::filesystem::path& png, const core::PolarScan& scan) {
  if (scan.intensities.empty() || scan.intensities.type() != CV_8UC1) {
    throw std::invalid_argument("write_mulran_polar_png: intensities must be non-empty CV_8UC1");
  }
  cv::Mat polar;
  cv::transpose(scan.intensities, polar);
  core::write_png_atomically(png, polar);
}

core::PolarScan read_mulran_ray_csv(const std::filesystem::path& csv,
                                    const core::RadarSensor& sensor) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) fail(csv, 0, "cannot open (expected a MulRan radar ray CSV)");
  in.seekg(0, std::ios::end);
  std::string text(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));

  core::PolarScan scan;
  scan.range_res_m = sensor.range_res_m;
  scan.azimuth_ccw = sensor.azimuth_ccw;
  scan.intensities.create(sensor.azimuths, sensor.bins, CV_8UC1);
  const double half_tick_deg = 180.0 / sensor.encoder_size;

  int row = 0;
  std::size_t number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t stop = text.find('\n', start);
    if (stop == std::string::npos) stop = text.size();
    ++number;
    const char* begin = text.data() + start;
    const char* end = text.data() + stop;
    start = stop + 1;
    if (end > begin && end[-1] == '\r') --end;
    while (end > begin && (end[-1] == ' ' || end[-1] == ',')) --end;
    if (begin == end) continue;
    if (row == sensor.azimuths) {
      fail(csv, number,
           "more than " + std::to_string(sensor.azimuths) + " azimuth lines (one sweep of " +
               sensor.name + ")");
    }

    FieldReader fields(begin, end);
    int64_t stamp_ns = 0, sweep = 0;
    double azimuth_deg = 0.0;
    int encoder = 0;
    if (!fields.next(stamp_ns) || !fields.next(azimuth_deg) || !fields.next(encoder) ||
        !fields.next(sweep)) {
      fail(csv, number, bad_line_message(begin, end, sensor.bins, fields));
    }
    uint8_t* out = scan.intensities.ptr<uint8_t>(row);
    for (int j = 0; j < sensor.bins; ++j) {
      if (fields.next_intensity(out[j])) continue;
      int value = 0;
      if (!fields.next(value)) fail(csv, number, bad_line_message(begin, end, sensor.bins, fields));
      if (value < 0 || value > 255) {
        fail(csv, number,
             "intensity " + std::to_string(value) + " of bin " + std::to_string(j) +
                 " is outside 0..255");
      }
      out[j] = static_cast<uint8_t>(value);
    }
    if (!fields.at_end()) fail(csv, number, bad_line_message(begin, end, sensor.bins, fields));
    if (encoder < 0 || encoder >= sensor.encoder_size) {
      fail(csv, number,
           "encoder " + std::to_string(encoder) + " is outside [0, " +
               std::to_string(sensor.encoder_size) + ")");
    }
    const double encoder_deg = 360.0 * encoder / sensor.encoder_size;
    if (std::abs(azimuth_deg - encoder_deg) > half_tick_deg) {
      fail(csv, number,
           "azimuth_deg " + std::to_string(azimuth_deg) + " disagrees with encoder " +
               std::to_string(encoder) + " (" + std::to_string(encoder_deg) + " deg)");
    }
    if (!scan.azimuth_stamps_ns.empty() && stamp_ns < scan.azimuth_stamps_ns.back()) {
      fail(csv, number,
           "timestamp " + std::to_string(stamp_ns) +
               " ns is earlier than the previous line's (timestamps must not "
               "decrease)");
    }
    scan.azimuth_stamps_ns.push_back(stamp_ns);
    scan.azimuths_rad.push_back(core::encoder_to_rad(encoder, sensor.encoder_size));
    scan.valid.push_back(1);
    ++row;
  }
  if (row != sensor.azimuths) {
    fail(csv, 0,
         "expected " + std::to_string(sensor.azimuths) + " azimuth lines (one sweep of " +
             sensor.name + "), got " + std::to_string(row));
  }
  if (const int bad = core::first_azimuth_out_of_order(scan.azimuths_rad); bad >= 0) {
    fail(csv, static_cast<std::size_t>(bad) + 1,
         "encoder azimuths must increase once around the circle");
  }
  scan.stamp_ns = scan.azimuth_stamps_ns.back();
  return scan;
}

}  // namespace rall::datasets
