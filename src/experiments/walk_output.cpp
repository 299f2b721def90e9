// The walking experiment's output (docs/walking.md): log.csv, one row per control period, and
// summary.json. The closed loop itself is runWalk in walk_experiment.cpp.

#include "idmpc/experiments/walk_experiment.hpp"

#include "idmpc/experiments/output_file.hpp"
#include "summary_json.hpp"

#include <iomanip>
#include <string>

#include <nlohmann/json.hpp>

#include "idmpc/error.hpp"

namespace idmpc::experiments {

namespace {

// The gait's feet order (Gait::standard).
constexpr const char* kFeet[4] = {"LF", "LH", "RF", "RH"};

void writeLog(std::ostream& csv, const std::vector<WalkRow>& log) {
  csv << "t,x,y,z,qx,qy,qz,qw,yaw,v_forward,v_lateral,v_vertical,yaw_rate,cmd_vx,cmd_vy,"
         "cmd_yaw_rate";
  for (const char* f : kFeet) {
    csv << "," << f << "_foot_z," << f << "_stance," << f << "_fx," << f << "_fy," << f << "_fz";
  }
  csv << ",min_cone_margin,update_ms,iterations,status\n";
  // min_cone_margin is +inf without cones: written "inf", which Python's float() reads back.
  csv << std::setprecision(9);
  for (const WalkRow& row : log) {
    csv << row.t << "," << row.base_pos.x() << "," << row.base_pos.y() << "," << row.base_pos.z();
    for (int k = 0; k < 4; ++k) csv << "," << row.base_quat[k];
    csv << "," << row.yaw;
    for (int k = 0; k < 3; ++k) csv << "," << row.v_heading[k];
    csv << "," << row.yaw_rate << "," << row.cmd_vx << "," << row.cmd_vy << ","
        << row.cmd_yaw_rate;
    for (size_t c = 0; c < 4; ++c) {
      const Vec3& f = row.force[c];
      csv << "," << row.foot_z[c] << "," << row.stance[c] << "," << f.x() << "," << f.y() << ","
          << f.z();
    }
    csv << "," << row.min_cone_margin << "," << row.update_ms << "," << row.iterations << ","
        << row.status << "\n";
  }
}

// The table's settings, and what no option sets.
nlohmann::json walkSettingsJson(const WalkSettings& s) {
  nlohmann::json j = settingsJson(walkSettingsTable(), s);
  j["inequalities"] = s.inequalities;
  j["video_width"] = s.video.width;
  j["video_height"] = s.video.height;
  return j;
}

}  // namespace

void writeWalk(const std::string& dir, const WalkSettings& s, const WalkSummary& r,
               const std::vector<WalkRow>& log) {
  // Checked before anything is written: a slip names its foot by the gait's order.
  for (const StanceSlip& slip : r.slips) {
    if (slip.foot < 0 || slip.foot >= 4) {
      fail("walk: a stance slip names foot ", slip.foot, " (the feet are 0 to 3: LF, LH, RF, RH)");
    }
  }
  writeOutputFile("walk", dir + "/log.csv", [&](std::ostream& csv) { writeLog(csv, log); });

  nlohmann::json j;
  j["success"] = r.success;
  writeTimings(r, j);
  writeVideo(r.video, j);
  j["gait"] = gaitKindName(s.gait);
  j["command"] = {{"vx", r.cmd_vx}, {"vy", r.cmd_vy}, {"yaw_rate", r.cmd_yaw_rate}};
  // Means over the last half of the run, in the heading frame.
  j["achieved"] = {{"vx", r.mean_vx}, {"vy", r.mean_vy}, {"yaw_rate", r.mean_yaw_rate}};
  j["vx_error_rel"] = r.vx_error_rel;
  j["vy_error_rel"] = r.vy_error_rel;
  j["yaw_rate_error_rel"] = r.yaw_rate_error_rel;
  j["vx_error"] = r.vx_error;
  j["vy_error"] = r.vy_error;
  j["yaw_rate_error"] = r.yaw_rate_error;
  j["lateral_drift_m"] = r.lateral_drift_m;
  j["distance_m"] = r.distance_m;
  j["min_base_height_m"] = r.min_base_height_m;
  j["base_contact"] = r.base_contact;
  j["max_slip_m"] = r.max_slip_m;
  nlohmann::json slips = nlohmann::json::array();
  for (const StanceSlip& slip : r.slips) {
    slips.push_back({{"foot", kFeet[slip.foot]},
                     {"t_start", slip.t_start},
                     {"t_end", slip.t_end},
                     {"slip_m", slip.slip_m}});
  }
  j["slips"] = slips;
  j["min_plan_contact_margin_n"] = finiteOrNull(r.min_plan_contact_margin);
  j["min_plan_torque_margin_nm"] = finiteOrNull(r.min_plan_torque_margin);
  j["max_commanded_torque_nm"] = r.max_commanded_torque_nm;
  j["max_applied_torque_nm"] = r.max_applied_torque_nm;
  j["settings"] = walkSettingsJson(s);

  writeOutputFile("walk", dir + "/summary.json",
                  [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace idmpc::experiments
