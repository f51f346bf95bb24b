#pragma once
// MulRan radar files (Navtech CIR204-H):
//
//   sensor_data/radar/polar/<timestamp_ns>.png  8-bit gray, one ROW per range bin (3360) and one
//     COLUMN per azimuth (400), no metadata. Public loaders read it this way; with no encoder
//     values the azimuths are ASSUMED uniform: column i at i / 400 * 2 pi.
//   ray CSV (the MulRan file player's per-azimuth records): one line per azimuth,
//     "timestamp_ns, azimuth_deg, encoder (of 5600), sweep_counter, 3360 intensities";
//     400 lines are one sweep, and the file is named by its LAST azimuth's timestamp.
#include <filesystem>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

// stamp_ns is the file name's timestamp (0 when the name is not an integer); no per-azimuth
// stamps. Throws base::InputError naming the file when it is not a complete 8-bit gray PNG
// of sensor.bins rows x sensor.azimuths columns.
core::PolarScan read_mulran_polar_png(const std::filesystem::path& png,
                                      const core::RadarSensor& sensor = core::cir204h());

// Writes scan.intensities transposed (bins x azimuths), atomically. Azimuths are not stored.
void write_mulran_polar_png(const std::filesystem::path& png, const core::PolarScan& scan);

// Azimuths from the encoder column. Throws base::InputError naming the file and line when a
// line lacks fields, a value does not parse, an intensity is outside 0..255, azimuth_deg and
// the encoder disagree by more than half a tick, timestamps decrease, or the file does not hold
// exactly sensor.azimuths lines.
core::PolarScan read_mulran_ray_csv(const std::filesystem::path& csv,
                                    const core::RadarSensor& sensor = core::cir204h());

}  // namespace rall::datasets
