#include "idmpc/rbd/robot_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/reduced_model.hpp"
#include "idmpc/rbd/srdf.hpp"
#include "idmpc/rbd/yaml_document.hpp"

namespace idmpc {
namespace {

// Reads the nodes of one robot file, each error naming the file, the key and its line.
class FileReader {
 public:
  explicit FileReader(std::string path) : path_(std::move(path)) {}

  template <typename... Args>
  [[noreturn]] void refuse(const YAML::Node& at, const Args&... args) const {
    fail("robot file '", path_, "', line ", yamlLine(at), ": ", args...);
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) refuse(node, "'", key, "' must be a text, got ", yamlKind(node));
    return node.Scalar();
  }
  // A number, the whole text read (yaml-cpp would read "010" in octal and "1.5x" as 1.5).
  double number(const YAML::Node& node, const std::string& key) const {
    const std::string t = text(node, key);
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x)) {
      refuse(node, "'", key, "' = '", t, "' is not a finite number");
    }
    return x;
  }
  double positive(const YAML::Node& node, const std::string& key) const {
    const double x = number(node, key);
    if (!(x > 0.0)) refuse(node, "'", key, "' must be positive, got ", x);
    return x;
  }
  bool boolean(const YAML::Node& node, const std::string& key) const {
    const std::string t = text(node, key);
    if (t == "true") return true;
    if (t == "false") return false;
    refuse(node, "'", key, "' must be true or false, got '", t, "'");
  }
  std::vector<double> numbers(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) refuse(node, "'", key, "' must be a list of numbers, got ", yamlKind(node));
    std::vector<double> x;
    for (const YAML::Node& item : node) x.push_back(number(item, key));
    return x;
  }
  std::vector<std::string> names(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) refuse(node, "'", key, "' must be a list of names, got ", yamlKind(node));
    std::vector<std::string> x;
    for (const YAML::Node& item : node) x.push_back(text(item, key));
    return x;
  }
  // The entries of a map, each key once and known.
  std::vector<std::pair<std::string, YAML::Node>> entries(const YAML::Node& map, const std::string& what,
                                                          const std::set<std::string>& known) const {
    if (!map.IsMap()) refuse(map, what, " must be a map of `key: value`, got ", yamlKind(map));
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = text(kv.first, "key");
      if (!known.empty() && known.count(key) == 0) {
        std::ostringstream os;
        for (const std::string& k : known) os << " " << k;
        refuse(kv.first, "unknown key '", key, "' in ", what, " (known:", os.str(), ")");
      }
      if (!seen.insert(key).second) refuse(kv.first, "key '", key, "' is given twice in ", what);
      out.emplace_back(key, kv.second);
    }
    return out;
  }
  // A path relative to the robot file.
  std::string resolve(const std::string& file) const {
    const std::filesystem::path p(file);
    if (p.is_absolute()) return file;
    return (std::filesystem::path(path_).parent_path() / p).lexically_normal().string();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct FootEntry {
  RobotFoot foot;
  std::string frame;
  Vec3 offset = Vec3::Zero();
  YAML::Node node;
};

FootEntry readFoot(const FileReader& r, const YAML::Node& node) {
  FootEntry e;
  e.node = node;
  bool has_radius = false, has_sole = false;
  for (const auto& [key, value] : r.entries(node, "a foot", {"name", "frame", "offset", "kind", "radius", "sole"})) {
    if (key == "name") e.foot.name = r.text(value, key);
    if (key == "frame") e.frame = r.text(value, key);
    if (key == "offset") {
      const std::vector<double> x = r.numbers(value, key);
      if (x.size() != 3) r.refuse(value, "'offset' needs 3 numbers (x y z in the frame), got ", x.size());
      e.offset = Vec3(x[0], x[1], x[2]);
    }
    if (key == "kind") {
      const std::string k = r.text(value, key);
      if (k != "point" && k != "surface") r.refuse(value, "'kind' must be point or surface, got '", k, "'");
      e.foot.kind = k == "point" ? FootKind::Point : FootKind::Surface;
    }
    if (key == "radius") {
      e.foot.radius = r.positive(value, key);
      has_radius = true;
    }
    if (key == "sole") {
      const std::vector<double> x = r.numbers(value, key);
      if (x.size() != 2 || !(x[0] > 0.0) || !(x[1] > 0.0)) {
        r.refuse(value, "'sole' needs 2 positive numbers (length, width), got ", x.size(), " numbers");
      }
      e.foot.sole_length = x[0];
      e.foot.sole_width = x[1];
      has_sole = true;
    }
  }
  if (e.frame.empty()) r.refuse(node, "a foot needs a 'frame'");
  if (e.foot.name.empty()) e.foot.name = e.frame;
  if (e.foot.kind == FootKind::Point && !has_radius) r.refuse(node, "point foot '", e.foot.name, "' needs a 'radius'");
  if (e.foot.kind == FootKind::Surface && !has_sole) r.refuse(node, "surface foot '", e.foot.name, "' needs a 'sole'");
  return e;
}

// The lowest point of a foot above the ground plane z = 0, at the placements in data.
double footBottom(const Model& model, const Data& data, const RobotFoot& foot) {
  const SE3 oMf = framePlacement(model, data, model.frameIndex(foot.name));
  if (foot.kind == FootKind::Point) return oMf.p.z() - foot.radius;
  // The sole's lowest corner.
  double z = oMf.p.z();
  for (double sx : {-0.5, 0.5}) {
    for (double sy : {-0.5, 0.5}) {
      z = std::min(z, (oMf.p + oMf.R * Vec3(sx * foot.sole_length, sy * foot.sole_width, 0.0)).z());
    }
  }
  return z;
}

}  // namespace

bool isRobotFile(const std::string& spec) {
  auto ends = [&spec](const std::string& s) {
    return spec.size() > s.size() && spec.compare(spec.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".yaml") || ends(".yml");
}

namespace {

// The file's top-level keys, read but not yet applied. yaml-cpp's default node tests true:
// what the file gives is kept apart by the has_ flags.
struct RobotFileKeys {
  UrdfOptions options;
  YAML::Node standing, feet, efforts;
  bool has_standing = false, has_feet = false, has_efforts = false;
};

RobotFileKeys readKeys(const FileReader& r, const YAML::Node& root, RobotDescription& robot) {
  RobotFileKeys k;
  k.options.root = RootJoint::FreeFlyer;
  for (const auto& [key, value] :
       r.entries(root, "the robot file", {"name", "urdf", "srdf", "standing", "root", "locked", "mimic",
                                          "strict", "effort_limits", "feet"})) {
    if (key == "name") robot.name = r.text(value, key);
    if (key == "urdf") robot.urdf_path = r.resolve(r.text(value, key));
    if (key == "srdf") robot.srdf_path = r.resolve(r.text(value, key));
    if (key == "standing") k.standing = value, k.has_standing = true;
    if (key == "root") {
      const std::string t = r.text(value, key);
      if (t != "floating" && t != "fixed") r.refuse(value, "'root' must be floating or fixed, got '", t, "'");
      k.options.root = t == "floating" ? RootJoint::FreeFlyer : RootJoint::Fixed;
    }
    if (key == "locked") robot.locked_joints = r.names(value, key);
    if (key == "mimic") {
      const std::string t = r.text(value, key);
      if (t != "lock" && t != "independent") r.refuse(value, "'mimic' must be lock or independent, got '", t, "'");
      k.options.mimic = t == "lock" ? MimicJoints::Lock : MimicJoints::Independent;
    }
    if (key == "strict") k.options.strict = r.boolean(value, key);
    if (key == "effort_limits") k.efforts = value, k.has_efforts = true;
    if (key == "feet") k.feet = value, k.has_feet = true;
  }
  return k;
}

// The full model's standing configuration: the SRDF state 'standing' names (or "standing"
// when the SRDF has one), the numbers 'standing' gives, else the neutral configuration.
VectorX standingConfiguration(const FileReader& r, const RobotFileKeys& k, const Model& full,
                              RobotDescription& robot) {
  VectorX q = neutralConfiguration(full);
  const bool numbers = k.has_standing && k.standing.IsSequence();
  if (!robot.srdf_path.empty()) {
    const Srdf srdf = readSrdf(robot.srdf_path);
    for (const SrdfGroupState& s : srdf.group_states) robot.srdf_states.push_back(s.name);
    const std::string state = k.has_standing && k.standing.IsScalar() ? k.standing.Scalar() : "standing";
    if (!numbers && (k.has_standing || srdf.hasGroupState(state))) {
      try {
        q = groupStateConfiguration(full, srdf, state);
      } catch (const Error& e) {
        if (k.has_standing) r.refuse(k.standing, e.what());
        throw;
      }
    }
  } else if (k.has_standing && k.standing.IsScalar()) {
    r.refuse(k.standing, "'standing' names a state '", k.standing.Scalar(), "' but the file gives no 'srdf'");
  }
  if (numbers) {
    const std::vector<double> x = r.numbers(k.standing, "standing");
    if (static_cast<int>(x.size()) != full.nq) {
      r.refuse(k.standing, "'standing' has ", x.size(), " numbers, the model's nq = ", full.nq);
    }
    q = Eigen::Map<const VectorX>(x.data(), full.nq);
    normalizeConfiguration(full, q);
  }
  return q;
}

void applyEffortLimits(const FileReader& r, const YAML::Node& efforts, Model& model) {
  for (const auto& [joint, value] : r.entries(efforts, "'effort_limits'", {})) {
    if (!model.hasJoint(joint)) r.refuse(value, "'effort_limits' names joint '", joint, "', which the model lacks");
    const JointModel& j = model.joints[model.jointIndex(joint)];
    if (j.nv != 1) r.refuse(value, "'effort_limits': joint '", joint, "' is not a 1-dof joint");
    // setLimits resets the soft range to the range: the URDF's <safety_controller> is kept.
    const double soft_lo = model.soft_lower_position_limit[j.idx_q], soft_hi = model.soft_upper_position_limit[j.idx_q];
    model.setLimits(joint, model.lower_position_limit[j.idx_q], model.upper_position_limit[j.idx_q],
                    model.velocity_limit[j.idx_v], r.positive(value, "effort_limits: " + joint));
    model.setSoftLimits(joint, soft_lo, soft_hi);
  }
}

// The feet, each at its frame (a frame of its own, "<name>" or "<frame>_contact", when it is
// named otherwise or offset from the frame).
void addFeet(const FileReader& r, const RobotFileKeys& k, Model& model, std::vector<RobotFoot>& feet) {
  if (k.has_feet && !k.feet.IsSequence()) r.refuse(k.feet, "'feet' must be a list of feet");
  std::set<std::string> foot_names;
  for (const YAML::Node& node : k.has_feet ? k.feet : YAML::Node(YAML::NodeType::Sequence)) {
    FootEntry e = readFoot(r, node);
    if (!foot_names.insert(e.foot.name).second) r.refuse(node, "foot '", e.foot.name, "' is given twice");
    int frame = -1;
    try {
      frame = model.frameIndex(e.frame);
    } catch (const Error& err) {
      r.refuse(node, "foot '", e.foot.name, "': ", err.what());
    }
    if (e.foot.name != e.frame || !e.offset.isZero(0.0)) {
      if (model.hasFrame(e.foot.name) && e.foot.name != e.frame) {
        r.refuse(node, "foot '", e.foot.name, "': the model has a frame of that name already; name the foot otherwise");
      }
      const Frame& f = model.frames[frame];
      const std::string name = e.foot.name == e.frame ? e.frame + "_contact" : e.foot.name;
      e.foot.name = name;
      model.addFrame(Frame{name, f.body, f.placement * SE3(Mat3::Identity(), e.offset), FrameKind::Operational});
    }
    feet.push_back(e.foot);
  }
}

// The standing height: the lowest foot on the ground (a floating base is lowered onto it).
void setStandingHeight(RobotDescription& robot) {
  const Model& model = robot.model;
  Data data(model);
  forwardKinematics(model, data, robot.q_standing);
  double lowest = std::numeric_limits<double>::infinity();
  for (const RobotFoot& foot : robot.feet) lowest = std::min(lowest, footBottom(model, data, foot));
  if (robot.feet.empty()) lowest = 0.0;  // an arm: heights from the world origin
  if (model.hasFreeFlyerRoot()) {
    robot.q_standing[2] -= lowest;
    robot.standing_height = robot.q_standing[2];
  } else {
    robot.standing_height = data.oMi[model.nbodies > 1 ? 1 : 0].p.z() - lowest;
  }
}

}  // namespace

RobotDescription loadRobotFile(const std::string& path, bool strict) {
  const FileReader r(path);
  const YAML::Node root = loadYamlDocument(readYamlFile(path, "robot file", "robot file"),
                                           "robot file '" + path + "'");
  if (root.IsNull()) fail("robot file '", path, "' is empty; it needs at least 'urdf' and 'feet'");
  RobotDescription robot;
  robot.path = path;
  RobotFileKeys keys = readKeys(r, root, robot);
  keys.options.strict = keys.options.strict || strict;
  if (robot.urdf_path.empty()) fail("robot file '", path, "' has no 'urdf'");
  if (robot.name.empty()) robot.name = std::filesystem::path(path).stem().string();

  const Model full = loadUrdf(robot.urdf_path, keys.options);
  const VectorX q_full = standingConfiguration(r, keys, full, robot);
  robot.model = lockJoints(full, robot.locked_joints, q_full);
  robot.q_standing = reducedConfiguration(full, robot.model, q_full);
  if (keys.has_efforts) applyEffortLimits(r, keys.efforts, robot.model);
  addFeet(r, keys, robot.model, robot.feet);
  setStandingHeight(robot);
  return robot;
}

std::string RobotDescription::describe() const {
  std::ostringstream os;
  os << std::setprecision(6);
  os << "robot " << name << " (" << path << ")\n";
  os << "urdf " << urdf_path << "\n";
  if (!srdf_path.empty()) {
    os << "srdf " << srdf_path << ", states:";
    for (const std::string& s : srdf_states) os << " " << s;
    os << "\n";
  }
  os << "locked joints:";
  for (const std::string& j : locked_joints) os << " " << j;
  os << (locked_joints.empty() ? " none\n" : "\n");
  os << "feet (" << feet.size() << "):\n";
  for (const RobotFoot& f : feet) {
    const Frame& frame = model.frames[model.frameIndex(f.name)];
    os << "  " << f.name << ": " << (f.kind == FootKind::Point ? "point" : "surface") << ", on body '"
       << model.body_names[frame.body] << "'";
    if (f.kind == FootKind::Point) os << ", radius " << f.radius << " m\n";
    else os << ", sole " << f.sole_length << " x " << f.sole_width << " m\n";
  }
  os << "standing height " << standing_height << " m\n";
  os << "standing q " << q_standing.transpose() << "\n";
  os << model.describe();
  return os.str();
}

}  // namespace idmpc
