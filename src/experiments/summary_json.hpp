#pragma once

// The fields every experiment's summary.json shares (the twin of setTimings in
// closed_loop.hpp, which fills them).

#include <cmath>

#include <nlohmann/json.hpp>

#include "idmpc/experiments/settings_table.hpp"
#include "idmpc/experiments/video_recording.hpp"

namespace idmpc::experiments {

template <class Summary>
void writeTimings(const Summary& r, nlohmann::json& j) {
  j["mean_update_ms"] = r.mean_update_ms;
  j["median_update_ms"] = r.median_update_ms;
  j["p99_update_ms"] = r.p99_update_ms;
  j["max_update_ms"] = r.max_update_ms;
  j["mean_residual_norm_before_update"] = r.mean_residual_norm_before_update;
  j["updates"] = r.updates;
  j["failures"] = r.failures;
  j["status"] = r.status;
  j["initialization"] = r.initialization;
}

/// Every setting of `table` in s, by its key ("settings" of summary.json).
template <class S>
nlohmann::json settingsJson(const SettingsTable<S>& table, const S& s) {
  nlohmann::json j = nlohmann::json::object();
  forEachValue(table, s, [&](const Setting<S>& setting, const auto& value) { j[setting.key] = value; });
  return j;
}

/// x, or null when it is not finite (a margin that was never recorded is +inf).
inline nlohmann::json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// "video": null when none was asked, else the file (as given), its frames and frame rate.
inline void writeVideo(const VideoRecord& v, nlohmann::json& j) {
  if (v.path.empty()) {
    j["video"] = nullptr;
    return;
  }
  j["video"] = {{"path", v.path},          {"frames", v.frames},
                {"stride", v.stride},      {"frame_rate", v.frame_rate},
                {"mean_frame_ms", v.mean_frame_ms},
                {"error", v.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.error)}};
}

}  // namespace idmpc::experiments
