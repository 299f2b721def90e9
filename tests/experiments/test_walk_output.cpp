// The walking experiment's settings checks and output files (no closed loop runs here):
// validate(WalkSettings) refuses each bad setting by name, writeWalk writes a log.csv of one
// line per row under a header naming every column, and a summary.json holding the summary.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "idmpc/error.hpp"
#include "idmpc/experiments/walk_experiment.hpp"

namespace {

using idmpc::SolverKind;
using idmpc::experiments::StanceSlip;
using idmpc::experiments::WalkRow;
using idmpc::experiments::WalkSettings;
using idmpc::experiments::WalkSummary;
namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The message of the idmpc::Error validate throws ("" if it does not throw).
std::string refusal(const WalkSettings& s) {
  try {
    idmpc::experiments::validate(s);
  } catch (const idmpc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(WalkSettingsCheck, DefaultsAndEdgeValuesAreAccepted) {
  EXPECT_EQ(refusal(WalkSettings{}), "");
  WalkSettings s;
  s.gait = idmpc::GaitKind::Stand;
  s.duty = 1.0;
  s.period = 0.0;
  s.vx = 1.5;
  s.vy = -1.5;
  s.yaw_rate = -2.0;
  s.threads = 0;
  s.raibert_gain = 0.0;
  s.swing_height = 0.0;
  s.stand_time = 0.0;
  s.push_duration = 0.0;
  s.sim_timestep = s.sampling_period = 5e-4;
  s.inequalities = false;
  EXPECT_EQ(refusal(s), "");
}

TEST(WalkSettingsCheck, EachBadSettingIsRefusedByName) {
  struct Case {
    const char* piece;  // the setting, as the message names it
    std::function<void(WalkSettings&)> set;
  };
  const std::vector<Case> cases = {
      {"duration", [](WalkSettings& s) { s.duration = 0.0; }},
      {"duration", [](WalkSettings& s) { s.duration = kInf; }},
      {"sampling period", [](WalkSettings& s) { s.sampling_period = 0.0; }},
      {"control periods", [](WalkSettings& s) { s.sampling_period = 1e-9; s.sim_timestep = 1e-9; }},
      {"MuJoCo time step", [](WalkSettings& s) { s.sim_timestep = 0.0; }},
      {"MuJoCo time step", [](WalkSettings& s) { s.sim_timestep = kNan; }},
      {"exceeds the sampling period", [](WalkSettings& s) { s.sampling_period = 2e-4; }},
      {"N (the horizon", [](WalkSettings& s) { s.N = 0; }},
      {"horizon T", [](WalkSettings& s) { s.T = 0.0; }},
      {"horizon T", [](WalkSettings& s) { s.T = kNan; }},
      {"newton_iterations", [](WalkSettings& s) { s.newton_iterations = 0; }},
      {"gait period", [](WalkSettings& s) { s.period = -0.1; }},
      {"gait period", [](WalkSettings& s) { s.period = 1e-3; }},  // below the sampling period
      {"duty factor", [](WalkSettings& s) { s.duty = -0.1; }},
      {"duty factor", [](WalkSettings& s) { s.duty = 1.01; }},
      {"forward velocity (--vx)", [](WalkSettings& s) { s.vx = 1.6; }},
      {"forward velocity (--vx)", [](WalkSettings& s) { s.vx = kNan; }},
      {"lateral velocity (--vy)", [](WalkSettings& s) { s.vy = -1.6; }},
      {"yaw rate (--yaw-rate)", [](WalkSettings& s) { s.yaw_rate = 2.1; }},
      {"standing time", [](WalkSettings& s) { s.stand_time = -0.1; }},
      {"base height", [](WalkSettings& s) { s.base_height = 0.0; }},
      {"swing height", [](WalkSettings& s) { s.swing_height = -0.01; }},
      {"Raibert gain", [](WalkSettings& s) { s.raibert_gain = -0.1; }},
      {"swing weight", [](WalkSettings& s) { s.swing_weight = -1.0; }},
      {"terminal weight", [](WalkSettings& s) { s.terminal_weight = -1.0; }},
      {"friction coefficient", [](WalkSettings& s) { s.friction_mu = 0.0; }},
      {"threads", [](WalkSettings& s) { s.threads = -1; }},
      {"push force", [](WalkSettings& s) { s.push_force = kNan; }},
      {"push time", [](WalkSettings& s) { s.push_time = -1.0; }},
      {"push duration", [](WalkSettings& s) { s.push_duration = -0.1; }},
      {"k_v", [](WalkSettings& s) { s.k_v = -1.0; }},
      {"k_q", [](WalkSettings& s) { s.k_q = kInf; }},
      {"height integral gain", [](WalkSettings& s) { s.height_integral_gain = -1.0; }},
      {"height integral limit", [](WalkSettings& s) { s.height_integral_limit = -1.0; }},
      {"minimum base height", [](WalkSettings& s) { s.min_height = 0.0; }},
      {"below the base height", [](WalkSettings& s) { s.min_height = 0.5; }},
      {"velocity tolerance", [](WalkSettings& s) { s.velocity_tol = 0.0; }},
      {"velocity floor (--velocity-floor)", [](WalkSettings& s) { s.velocity_floor = 0.0; }},
      {"yaw rate floor (--yaw-rate-floor)", [](WalkSettings& s) { s.yaw_rate_floor = kNan; }},
      {"shorter than one control period", [](WalkSettings& s) { s.duration = 1e-3; }},
      {"drift tolerance", [](WalkSettings& s) { s.drift_tol = 0.0; }},
      {"slip tolerance", [](WalkSettings& s) { s.slip_tol = 0.0; }},
      {"cone tolerance", [](WalkSettings& s) { s.cone_tol = 0.0; }},
      {"Newton solver only", [](WalkSettings& s) { s.solver = SolverKind::CGmres; }},
      {"frame rate (--video-fps)", [](WalkSettings& s) { s.video.fps = 0.0; }},
  };
  for (const Case& c : cases) {
    WalkSettings s;
    c.set(s);
    const std::string message = refusal(s);
    EXPECT_EQ(message.rfind("walk: ", 0), 0u) << c.piece << ": " << message;
    EXPECT_NE(message.find(c.piece), std::string::npos) << c.piece << ": " << message;
  }
}

// Issue 32, item 17: |mean - command| <= max(velocity_tol |command|, floor) for each of vx,
// vy and the yaw rate (docs/walking.md, "Success"). The check was relative only: a command
// of 1e-320 m/s failed, and a zero command did not check its component at all.
TEST(WalkSuccess, VelocityBarIsRelativeWithAnAbsoluteFloor) {
  using idmpc::experiments::velocityWithinTolerance;
  WalkSettings s;  // velocity_tol 0.1, floors 0.02 m/s and 0.02 rad/s
  EXPECT_TRUE(velocityWithinTolerance(s, 0.0, 0.0, 0.0));
  EXPECT_TRUE(velocityWithinTolerance(s, 0.019, -0.019, 0.019));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.021, 0.0, 0.0));   // zero command, moving forward
  EXPECT_FALSE(velocityWithinTolerance(s, 0.0, -0.021, 0.0));  // ... sideways
  EXPECT_FALSE(velocityWithinTolerance(s, 0.0, 0.0, 0.021));   // ... turning
  s.vx = 1e-320;
  EXPECT_TRUE(velocityWithinTolerance(s, 0.0, 0.0, 0.0));
  EXPECT_TRUE(velocityWithinTolerance(s, -0.01, 0.0, 0.0));
  s.vx = 0.5;  // 10 % of it, 0.05 m/s, is above the floor
  EXPECT_TRUE(velocityWithinTolerance(s, 0.46, 0.0, 0.0));
  EXPECT_TRUE(velocityWithinTolerance(s, 0.54, 0.0, 0.0));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.44, 0.0, 0.0));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.5, 0.03, 0.0));  // the lateral floor still holds
  s.vx = 0.0;
  s.yaw_rate = -0.5;
  EXPECT_TRUE(velocityWithinTolerance(s, 0.0, 0.0, -0.46));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.0, 0.0, -0.44));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.0, 0.0, 0.5));
  s.yaw_rate = 0.0;
  s.velocity_floor = 0.1;
  s.yaw_rate_floor = 0.001;
  EXPECT_TRUE(velocityWithinTolerance(s, 0.09, -0.09, 0.0009));
  EXPECT_FALSE(velocityWithinTolerance(s, 0.0, 0.0, 0.0011));
}

TEST(WalkSettingsCheck, TheRefusalGivesTheValue) {
  WalkSettings s;
  s.vx = 1.75;
  EXPECT_NE(refusal(s).find("got 1.75"), std::string::npos) << refusal(s);
}

// A fresh folder for one test's files.
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("idmpc_test_walk_output_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

std::vector<std::string> readLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Three control periods whose entries differ from row to row and from field to field.
std::vector<WalkRow> syntheticLog() {
  std::vector<WalkRow> log;
  for (int k = 0; k < 3; ++k) {
    WalkRow r{};
    r.t = 2.5e-3 * k;
    r.base_pos = idmpc::Vec3(0.01 * k, -0.02 * k, 0.47);
    r.base_quat = idmpc::Vec4(0.0, 0.0, 0.1 * k, 1.0);
    r.yaw = 0.2 * k;
    r.v_heading = idmpc::Vec3(0.3 + k, 0.05, -0.01);
    r.yaw_rate = 0.4;
    r.cmd_vx = 0.5;
    r.cmd_vy = -0.1;
    r.cmd_yaw_rate = 0.25;
    for (int c = 0; c < 4; ++c) {
      r.foot_z[c] = 0.02 + 0.01 * c + 0.001 * k;
      r.stance[c] = (c + k) % 2;
      r.force[c] = idmpc::Vec3(1.0 + c, 2.0 + c, 100.0 * (c + 1) + k);
    }
    r.min_cone_margin = k == 1 ? kInf : 3.5 + k;
    r.update_ms = 1.25 + k;
    r.iterations = 1;
    r.status = k == 2 ? 3 : 0;
    log.push_back(r);
  }
  return log;
}

WalkSummary syntheticSummary() {
  WalkSummary r;
  r.success = true;
  r.status = "ok";
  r.initialization = "converged";
  r.cmd_vx = 0.5;
  r.cmd_vy = -0.1;
  r.cmd_yaw_rate = 0.25;
  r.mean_vx = 0.47;
  r.mean_vy = -0.08;
  r.mean_yaw_rate = 0.24;
  r.vx_error_rel = 0.06;
  r.yaw_rate_error_rel = 0.04;
  r.vx_error = 0.03;
  r.vy_error = 0.02;
  r.yaw_rate_error = 0.01;
  r.lateral_drift_m = 0.03;
  r.distance_m = 4.5;
  r.min_base_height_m = 0.44;
  r.max_slip_m = 0.007;
  r.slips = {StanceSlip{0, 1.0, 1.3, 0.002}, StanceSlip{3, 1.25, 1.55, 0.007}};
  r.min_plan_torque_margin = 12.5;  // the contact margin stays +inf: null in the JSON
  r.max_commanded_torque_nm = 61.0;
  r.max_applied_torque_nm = 60.0;
  r.mean_update_ms = 1.5;
  r.median_update_ms = 1.4;
  r.p99_update_ms = 2.2;
  r.max_update_ms = 2.4;
  r.updates = 3;
  r.failures = 1;
  return r;
}

TEST(WalkOutput, LogHasTheHeaderAndOneLinePerRow) {
  const fs::path dir = freshDir("log");
  WalkSettings s;
  const std::vector<WalkRow> log = syntheticLog();
  idmpc::experiments::writeWalk(dir.string(), s, syntheticSummary(), log);
  const std::vector<std::string> lines = readLines(dir / "log.csv");
  ASSERT_EQ(lines.size(), 1 + log.size());
  std::vector<std::string> expected = {"t",  "x",  "y",  "z",  "qx", "qy", "qz", "qw", "yaw",
                                       "v_forward", "v_lateral", "v_vertical", "yaw_rate",
                                       "cmd_vx", "cmd_vy", "cmd_yaw_rate"};
  for (const char* f : {"LF", "LH", "RF", "RH"}) {
    for (const char* q : {"_foot_z", "_stance", "_fx", "_fy", "_fz"}) {
      expected.push_back(std::string(f) + q);
    }
  }
  for (const char* q : {"min_cone_margin", "update_ms", "iterations", "status"}) {
    expected.push_back(q);
  }
  const std::vector<std::string> header = split(lines[0]);
  ASSERT_EQ(header, expected);

  // Every line has a cell per column, and the cells are the rows' values.
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = split(lines[k]);
    ASSERT_EQ(cells.size(), header.size()) << lines[k];
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  for (size_t k = 0; k < log.size(); ++k) {
    const WalkRow& r = log[k];
    auto value = [&](const std::string& name) { return std::stod(rows[k].at(name)); };
    EXPECT_DOUBLE_EQ(value("t"), r.t);
    EXPECT_DOUBLE_EQ(value("y"), r.base_pos.y());
    EXPECT_DOUBLE_EQ(value("qz"), r.base_quat[2]);
    EXPECT_DOUBLE_EQ(value("qw"), r.base_quat[3]);
    EXPECT_DOUBLE_EQ(value("v_forward"), r.v_heading.x());
    EXPECT_DOUBLE_EQ(value("v_vertical"), r.v_heading.z());
    EXPECT_DOUBLE_EQ(value("cmd_vy"), r.cmd_vy);
    EXPECT_DOUBLE_EQ(value("LH_foot_z"), r.foot_z[1]);
    EXPECT_EQ(rows[k].at("RF_stance"), std::to_string(r.stance[2]));
    EXPECT_DOUBLE_EQ(value("RH_fx"), r.force[3].x());
    EXPECT_DOUBLE_EQ(value("RF_fz"), r.force[2].z());
    EXPECT_DOUBLE_EQ(value("update_ms"), r.update_ms);
    EXPECT_EQ(rows[k].at("status"), std::to_string(r.status));
  }
  EXPECT_EQ(rows[1].at("min_cone_margin"), "inf");  // +inf without cones, never "nan"
  EXPECT_DOUBLE_EQ(std::stod(rows[2].at("min_cone_margin")), 5.5);
}

TEST(WalkOutput, SummaryParsesBackWithEveryField) {
  const fs::path dir = freshDir("summary");
  WalkSettings s;
  s.gait = idmpc::GaitKind::Crawl;
  s.vx = 0.5;
  s.vy = -0.1;
  s.yaw_rate = 0.25;
  s.swing_height = 0.07;
  s.inequalities = false;
  idmpc::experiments::writeWalk(dir.string(), s, syntheticSummary(), syntheticLog());
  std::ifstream in(dir / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("success"), true);
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("initialization"), "converged");
  EXPECT_DOUBLE_EQ(j.at("command").at("vx").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("command").at("vy").get<double>(), -0.1);
  EXPECT_DOUBLE_EQ(j.at("command").at("yaw_rate").get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j.at("achieved").at("vx").get<double>(), 0.47);
  EXPECT_DOUBLE_EQ(j.at("achieved").at("vy").get<double>(), -0.08);
  EXPECT_DOUBLE_EQ(j.at("achieved").at("yaw_rate").get<double>(), 0.24);
  EXPECT_DOUBLE_EQ(j.at("vx_error_rel").get<double>(), 0.06);
  EXPECT_DOUBLE_EQ(j.at("yaw_rate_error_rel").get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(j.at("vx_error").get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(j.at("vy_error").get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(j.at("yaw_rate_error").get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j.at("lateral_drift_m").get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(j.at("distance_m").get<double>(), 4.5);
  EXPECT_DOUBLE_EQ(j.at("min_base_height_m").get<double>(), 0.44);
  EXPECT_EQ(j.at("base_contact"), false);
  EXPECT_DOUBLE_EQ(j.at("max_slip_m").get<double>(), 0.007);
  ASSERT_EQ(j.at("slips").size(), 2u);
  EXPECT_EQ(j.at("slips")[0].at("foot"), "LF");
  EXPECT_EQ(j.at("slips")[1].at("foot"), "RH");
  EXPECT_DOUBLE_EQ(j.at("slips")[1].at("t_start").get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(j.at("slips")[1].at("t_end").get<double>(), 1.55);
  EXPECT_DOUBLE_EQ(j.at("slips")[1].at("slip_m").get<double>(), 0.007);
  EXPECT_TRUE(j.at("min_plan_contact_margin_n").is_null());  // +inf
  EXPECT_DOUBLE_EQ(j.at("min_plan_torque_margin_nm").get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j.at("max_commanded_torque_nm").get<double>(), 61.0);
  EXPECT_DOUBLE_EQ(j.at("max_applied_torque_nm").get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j.at("p99_update_ms").get<double>(), 2.2);
  EXPECT_DOUBLE_EQ(j.at("max_update_ms").get<double>(), 2.4);
  EXPECT_EQ(j.at("updates"), 3);
  EXPECT_EQ(j.at("failures"), 1);
  EXPECT_TRUE(j.at("video").is_null());  // none was asked

  const nlohmann::json& set = j.at("settings");
  EXPECT_EQ(set.at("gait"), "crawl");
  EXPECT_EQ(set.at("solver"), "newton");
  EXPECT_DOUBLE_EQ(set.at("vx").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(set.at("swing_height").get<double>(), 0.07);
  EXPECT_EQ(set.at("inequalities"), false);
  EXPECT_EQ(set.at("N"), s.N);
  EXPECT_DOUBLE_EQ(set.at("T").get<double>(), s.T);
  EXPECT_DOUBLE_EQ(set.at("raibert_gain").get<double>(), s.raibert_gain);
  EXPECT_DOUBLE_EQ(set.at("slip_tol").get<double>(), s.slip_tol);
  EXPECT_DOUBLE_EQ(set.at("velocity_floor").get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(set.at("yaw_rate_floor").get<double>(), 0.02);
  // WalkSettings' 36 fields and the video request's fps, width and height.
  EXPECT_EQ(set.size(), 39u) << set.dump(2);
}

TEST(WalkOutput, AFolderThatCannotBeWrittenIsAnErrorNamingTheFile) {
  const fs::path dir = freshDir("missing") / "no" / "such" / "folder";
  try {
    idmpc::experiments::writeWalk(dir.string(), WalkSettings{}, syntheticSummary(),
                                  syntheticLog());
    FAIL() << "writeWalk wrote into a folder that does not exist";
  } catch (const idmpc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk: cannot write"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("log.csv"), std::string::npos) << e.what();
  }
}

// Issue 32, item 6: a write that fails (a full disk) names the file; the stream's buffer
// used to hide it until the file was closed, unchecked.
TEST(WalkOutput, AFullDiskIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  for (const char* file : {"log.csv", "summary.json"}) {
    const fs::path dir = freshDir(std::string("full_") + file);
    fs::create_symlink("/dev/full", dir / file);
    try {
      idmpc::experiments::writeWalk(dir.string(), WalkSettings{}, syntheticSummary(),
                                    syntheticLog());
      FAIL() << "writeWalk wrote " << file << " into /dev/full";
    } catch (const idmpc::Error& e) {
      const std::string expected =
          "walk: cannot write '" + (dir / file).string() + "': No space left on device";
      EXPECT_EQ(e.what(), expected);
    }
  }
}

TEST(WalkOutput, ASlipOfAnUnknownFootIsRefusedBeforeAnyFile) {
  const fs::path dir = freshDir("badfoot");
  WalkSummary r = syntheticSummary();
  r.slips.push_back(StanceSlip{4, 2.0, 2.2, 0.001});
  EXPECT_THROW(idmpc::experiments::writeWalk(dir.string(), WalkSettings{}, r, syntheticLog()),
               idmpc::Error);
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
