#include "view/scene_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "collision/clearance.hpp"
#include "core/kinematics.hpp"
#include "core/output_file.hpp"
#include "core/rotation.hpp"
#include "view/page_assets.hpp"

namespace srw {

namespace {

using nlohmann::json;

// Short numbers keep the page small: 1e-5 m is far below a pixel.
double rounded(double x) { return std::round(x * 1e5) / 1e5; }

void append(json& array, const Vec3& v) {
  for (int i = 0; i < 3; ++i) array.push_back(rounded(v[i]));
}

json vec(const Vec3& v) {
  json a = json::array();
  append(a, v);
  return a;
}

json quaternion(const Mat3& R) {
  const Eigen::Vector4d q = quaternionFromRotation(R);
  return json::array({rounded(q[0]), rounded(q[1]), rounded(q[2]), rounded(q[3])});
}

std::string hexColor(unsigned rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%06x", rgb & 0xffffffu);
  return text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("srview: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool fileExists(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }

json shapeJson(const CollisionShape& s) {
  json o;
  switch (s.type) {
    case CollisionShape::Type::Capsule:
      o = {{"type", "capsule"}, {"radius", s.radius}, {"from", vec(s.from)}, {"to", vec(s.to)}};
      break;
    case CollisionShape::Type::Cylinder:
      o = {{"type", "cylinder"}, {"radius", s.radius}, {"length", s.length}, {"center", vec(s.center)},
           {"axis", vec(s.axis)}};
      break;
    case CollisionShape::Type::Box:
      o = {{"type", "box"}, {"size", vec(s.size)}, {"center", vec(s.center)}, {"quaternion", quaternion(s.R_BodyShape)}};
      break;
    case CollisionShape::Type::Sphere:
      o = {{"type", "sphere"}, {"radius", s.radius}, {"center", vec(s.center)}};
      break;
  }
  return o;
}

// The tool frame: link 7's axes at the tool point (planning's convention).
double rotationAngle(const Mat3& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

// Replaces each {{NAME}} of the template once, in order, never inside
// inserted text (three.js could contain the marker syntax).
std::string fillTemplate(const std::string& page, const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  out.reserve(page.size() + 1024);
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page.find("{{", at);
    if (open == std::string::npos) break;
    const std::size_t close = page.find("}}", open);
    if (close == std::string::npos) break;
    const std::string name = page.substr(open + 2, close - open - 2);
    out.append(page, at, open - at);
    bool found = false;
    for (const auto& [key, value] : values)
      if (key == name) {
        out += value;
        found = true;
      }
    if (!found) throw std::logic_error("srview: page template names unknown value " + name);
    at = close + 2;
  }
  out.append(page, at, std::string::npos);
  return out;
}

std::string htmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// Inside <script>, "</" could end the element early; JSON allows "<\/".
std::string scriptSafeJson(const json& value) {
  std::string text = finiteJsonText(value, "the view's scene", -1);
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string checkedScript(std::string text, const std::string& source) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("</script") != std::string::npos)
    throw std::runtime_error("srview: " + source + " contains </script> and cannot be inlined");
  return text;
}

}  // namespace

std::string threeJsDirectory() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("SRW_THREE_JS_DIR"); env && *env) tried.emplace_back(env);
  if (*kThreeJsConfiguredDirectory) tried.emplace_back(kThreeJsConfiguredDirectory);
  tried.emplace_back("/usr/share/javascript/three");
  for (const std::string& dir : tried)
    if (fileExists(dir + "/three.min.js")) return dir;
  std::string list;
  for (const std::string& dir : tried) list += (list.empty() ? "" : ", ") + dir;
  throw std::runtime_error("srview: three.js not found (no three.min.js in " + list +
                           "); install Debian's libjs-three or set SRW_THREE_JS_DIR");
}

std::vector<int> decimatedSamples(int samples, int max_frames, const std::vector<int>& must_keep) {
  if (samples < 0) throw std::invalid_argument("decimatedSamples: negative sample count");
  if (max_frames < 2) throw std::invalid_argument("decimatedSamples: max_frames must be at least 2");
  std::vector<int> kept;
  if (samples == 0) return kept;
  const int stride = (samples + max_frames - 1) / max_frames;
  for (int k = 0; k < samples; k += stride) kept.push_back(k);
  kept.push_back(samples - 1);
  for (int k : must_keep)
    if (k >= 0 && k < samples) kept.push_back(k);
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

void keepCentreOfMassFixed(const Model& model, ConfigurationSamples& samples) {
  if (samples.q.empty()) return;
  Data data(model);
  auto centreOfMass = [&](const VecX& q) {
    forwardKinematics(model, data, q);
    return srw::centerOfMass(model, data);
  };
  const Vec3 c0 = centreOfMass(samples.q.front());
  for (VecX& q : samples.q) q.head<3>() += c0 - centreOfMass(q);
}

ViewPage viewPage(const Model& model, const ViewScene& scene, const ViewOptions& options) {
  const ConfigurationSamples& samples = scene.samples;
  const int n = static_cast<int>(samples.q.size());
  if (n == 0) throw std::invalid_argument("srview: the history has no instant to show");
  if (samples.time.size() != samples.q.size())
    throw std::invalid_argument("srview: times and configurations differ in number");
  for (const VecX& q : samples.q)
    if (q.size() != model.nq) throw std::invalid_argument("srview: a configuration is not of size nq");
  if (!scene.world_motion.empty() && scene.world_motion.size() != samples.q.size())
    throw std::invalid_argument("srview: world_motion must have one displacement per sample, or none");
  for (const ViewGrasp& g : scene.grasps)
    if (g.arm < 0 || g.arm >= static_cast<int>(model.arms.size()))
      throw std::invalid_argument("srview: a grasp names no arm of the robot");

  const CollisionModel cm(model, scene.world, scene.collision_options);
  CollisionData cd(cm);
  const int objects = static_cast<int>(cm.objects().size());

  // Clearance at every sample, to keep each category's closest approach.
  std::array<double, kPairCategoryCount> best;
  best.fill(std::numeric_limits<double>::infinity());
  std::array<int, kPairCategoryCount + 1> best_sample;
  best_sample.fill(-1);
  double best_overall = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const ClearanceResult c = clearance(cm, cd, samples.q[k]);
    for (int i = 0; i < kPairCategoryCount; ++i)
      if (c.by_category[i].pair >= 0 && c.by_category[i].distance < best[i]) {
        best[i] = c.by_category[i].distance;
        best_sample[i] = k;
      }
    if (c.minimum.pair >= 0 && c.minimum.distance < best_overall) {
      best_overall = c.minimum.distance;
      best_sample[kPairCategoryCount] = k;
    }
  }
  const std::vector<int> kept =
      decimatedSamples(n, options.max_frames, std::vector<int>(best_sample.begin(), best_sample.end()));

  // Categories that have pairs, in the library's order.
  std::vector<int> categories;
  for (int i = 0; i < kPairCategoryCount; ++i)
    if (std::any_of(cm.pairs().begin(), cm.pairs().end(),
                    [i](const CollisionPair& p) { return static_cast<int>(p.category) == i; }))
      categories.push_back(i);
  const unsigned category_colors[kPairCategoryCount] = {0xffffff, 0xff80ff, 0x80ffff, 0xffff80, 0xff9060};

  json data;
  data["title"] = scene.title;
  data["margin"] = scene.margin;
  data["colors"] = {{"background", hexColor(ViewColors::background)}, {"below_margin", hexColor(ViewColors::below_margin)}};
  const ViewCamera& c = options.camera;
  data["camera"] = {{"position", vec(c.position)}, {"look_at", vec(c.look_at)}, {"up", vec(c.up)}, {"fov_deg", c.fov_deg}};
  data["inertial_axis_length"] = 1.5;
  json bodies = json::array();
  for (const Body& b : model.bodies) bodies.push_back({{"name", b.name}});
  data["bodies"] = bodies;
  json arms = json::array();
  for (std::size_t a = 0; a < model.arms.size(); ++a)
    arms.push_back({{"name", model.arms[a].name}, {"color", hexColor(ViewColors::arm(static_cast<int>(a)))}});
  data["arms"] = arms;
  json object_list = json::array();
  for (const GeometryObject& o : cm.objects()) {
    json j = shapeJson(o.shape);
    j["name"] = o.name;
    j["body"] = o.body;
    j["color"] = hexColor(o.body < 0 ? ViewColors::world : o.arm < 0 ? ViewColors::base : ViewColors::arm(o.arm));
    object_list.push_back(j);
  }
  data["objects"] = object_list;
  json frames = json::array();
  for (const ViewGrasp& g : scene.grasps) {
    const std::string arm = model.arms[g.arm].name;
    frames.push_back({{"name", arm + " grasp"}, {"kind", "grasp"}, {"position", vec(g.X_IG.translation())},
                      {"quaternion", quaternion(g.X_IG.linear())}});
    frames.push_back({{"name", arm + " pre-grasp"}, {"kind", "pregrasp"}, {"position", vec(g.X_IPreGrasp.translation())},
                      {"quaternion", quaternion(g.X_IPreGrasp.linear())}});
  }
  data["frames"] = frames;
  json category_list = json::array();
  for (int i : categories)
    category_list.push_back({{"name", pairCategoryName(static_cast<PairCategory>(i))}, {"color", hexColor(category_colors[i])}});
  data["categories"] = category_list;
  json pair_names = json::array();
  for (int p = 0; p < static_cast<int>(cm.pairs().size()); ++p) pair_names.push_back(cm.pairName(p));
  data["pair_names"] = pair_names;

  json frame_list = json::array();
  std::vector<double> object_clearance(objects);
  for (int k : kept) {
    const VecX& q = samples.q[k];
    updatePlacements(cm, cd, q);
    const Data& kin = cd.kinematics;
    json f;
    f["time"] = samples.time[k];
    json poses = json::array();
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      append(poses, kin.p_IL[b]);
      for (const auto& x : quaternion(kin.R_IL[b])) poses.push_back(x);
    }
    f["poses"] = poses;
    if (!scene.world_motion.empty()) {
      json motion = json::array();
      append(motion, scene.world_motion[k].translation());
      for (const auto& x : quaternion(scene.world_motion[k].linear())) motion.push_back(x);
      f["world_motion"] = motion;
    }
    // Every checked pair: each object's clearance and each category's minimum.
    std::fill(object_clearance.begin(), object_clearance.end(), std::numeric_limits<double>::infinity());
    std::array<PairDistance, kPairCategoryCount> closest;
    for (int p = 0; p < static_cast<int>(cm.pairs().size()); ++p) {
      const PairDistance d = pairDistance(cm, cd, p);
      const CollisionPair& pair = cm.pairs()[p];
      for (int o : {pair.first, pair.second}) object_clearance[o] = std::min(object_clearance[o], d.distance);
      PairDistance& best_of_category = closest[static_cast<int>(pair.category)];
      if (d.distance < best_of_category.distance) best_of_category = d;
    }
    json clearance_list = json::array();
    for (double d : object_clearance) clearance_list.push_back(std::isfinite(d) ? json(rounded(d)) : json(nullptr));
    f["clearance"] = clearance_list;
    json closest_list = json::array();
    for (int i : categories) {
      const PairDistance& d = closest[i];
      if (d.pair < 0) {
        closest_list.push_back(nullptr);
        continue;
      }
      json points = json::array();
      append(points, d.p_IA);
      append(points, d.p_IB);
      closest_list.push_back({{"pair", d.pair}, {"distance", rounded(d.distance)}, {"points", points}});
    }
    f["closest"] = closest_list;
    const Vec3 rpy = rollPitchYawFromRotation(kin.R_IL[0]) * (180.0 / M_PI);
    f["base_rpy_deg"] = vec(rpy);
    json tools = json::array();
    std::vector<Eigen::Isometry3d> tool_poses;
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      tool_poses.push_back(toolPose(model, kin, static_cast<int>(a)));
      append(tools, tool_poses.back().translation());
    }
    f["tools"] = tools;
    if (!scene.grasps.empty()) {
      json errors = json::array();
      for (std::size_t a = 0; a < model.arms.size(); ++a) {
        const auto g = std::find_if(scene.grasps.begin(), scene.grasps.end(),
                                    [a](const ViewGrasp& x) { return x.arm == static_cast<int>(a); });
        if (g == scene.grasps.end()) {
          errors.push_back(nullptr);
          continue;
        }
        const double position = (tool_poses[a].translation() - g->X_IG.translation()).norm();
        const double angle = rotationAngle(g->X_IG.linear().transpose() * tool_poses[a].linear());
        errors.push_back(json::array({rounded(position), rounded(angle)}));
      }
      f["tool_errors"] = errors;
    }
    frame_list.push_back(f);
  }
  data["frames_data"] = frame_list;

  const std::string three_dir = options.three_js_directory.empty() ? threeJsDirectory() : options.three_js_directory;
  const std::string three = checkedScript(readFile(three_dir + "/three.min.js"), three_dir + "/three.min.js");
  const std::string controls_file = three_dir + "/examples/js/controls/OrbitControls.js";
  const std::string controls = checkedScript(readFile(controls_file), controls_file);
  // three.min.js sets REVISION="111" (r111) near its start.
  std::string three_revision = "unknown";
  if (const std::size_t at = three.find("REVISION=\""); at != std::string::npos) {
    const std::size_t begin = at + 10, end = three.find('"', begin);
    if (end != std::string::npos && end - begin < 16) three_revision = three.substr(begin, end - begin);
  }
  data["three_revision"] = three_revision;

  ViewPage page;
  page.samples = n;
  page.frames = static_cast<int>(kept.size());
  page.three_revision = three_revision;
  page.html = fillTemplate(kPageHtml, {{"TITLE", htmlEscaped(scene.title)},
                                       {"THREE_REVISION", three_revision},
                                       {"DATA", scriptSafeJson(data)},
                                       {"THREE_JS", three},
                                       {"ORBIT_CONTROLS_JS", controls},
                                       {"PAGE_JS", checkedScript(kPageJs, "view/page.js")}});
  return page;
}

}  // namespace srw
