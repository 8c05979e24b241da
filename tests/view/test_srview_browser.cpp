// srview's page in a real browser: Debian's chromium, headless, WebGL on its
// software renderer (SwiftShader). Each view is one chromium run that both
// dumps the DOM (the page's status: ready, errors, the canvas and camera it
// used) and takes a screenshot; the screenshot's pixels are decoded (libpng)
// and compared with the colours the bodies must have at the projections of
// known points, projected here from the model's kinematics and the camera
// the page was told to use (its URL), independently of the page's code.
// The screenshots stay in build/tests/view/screenshots/.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/joint_trajectory.hpp"
#include "core/kinematics.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"
#include "view/scene_view.hpp"

namespace srw {
namespace {

using testing::runCommand;
using testing::TemporaryDirectory;

constexpr int kWidth = 900, kHeight = 700;

struct Camera {
  Vec3 position, look_at, up = Vec3::UnitZ();
  double fov_deg = 40.0;
  std::string urlParameters() const {
    std::ostringstream s;
    s.precision(10);
    s << "camera=" << position[0] << "," << position[1] << "," << position[2] << "," << look_at[0] << ","
      << look_at[1] << "," << look_at[2] << "&up=" << up[0] << "," << up[1] << "," << up[2] << "&fov=" << fov_deg;
    return s.str();
  }
};

// A pinhole camera looking from `position` at `look_at` (OpenGL's lookAt and
// perspective): pixel coordinates, x right and y down from the top-left.
Eigen::Vector2d project(const Camera& c, const Vec3& p_I) {
  const Vec3 forward = (c.look_at - c.position).normalized();
  const Vec3 right = forward.cross(c.up).normalized();
  const Vec3 up = right.cross(forward);
  const Vec3 d = p_I - c.position;
  const double depth = forward.dot(d);
  const double tan_half = std::tan(c.fov_deg * M_PI / 360.0);
  const double aspect = static_cast<double>(kWidth) / kHeight;
  const double x_ndc = right.dot(d) / (depth * tan_half * aspect), y_ndc = up.dot(d) / (depth * tan_half);
  return {(x_ndc + 1.0) / 2.0 * kWidth, (1.0 - y_ndc) / 2.0 * kHeight};
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
  Eigen::Vector3d at(int x, int y) const {
    const unsigned char* p = &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
    return {double(p[0]), double(p[1]), double(p[2])};
  }
};

Image readPng(const std::string& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Image out;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return out;
  image.format = PNG_FORMAT_RGBA;
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) return {};
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  return out;
}

// The colour classes the page promises (ViewColors). A lit surface is its
// colour scaled by the light it gets (white ambient 0.45 plus up to 0.55
// headlight), the background is exact.
enum class Paint { Background, Base, Arm1, Arm2, Arm3, Target, BelowMargin, Unknown };
const char* paintName(Paint p) {
  static const char* names[] = {"background", "base", "arm1", "arm2", "arm3", "target", "below-margin", "unknown"};
  return names[static_cast<int>(p)];
}

Eigen::Vector3d rgb(unsigned c) { return {double((c >> 16) & 255), double((c >> 8) & 255), double(c & 255)}; }

Paint classify(const Eigen::Vector3d& pixel) {
  const std::pair<Paint, unsigned> lit[] = {{Paint::Base, ViewColors::base},       {Paint::Arm1, ViewColors::arms[0]},
                                            {Paint::Arm2, ViewColors::arms[1]},    {Paint::Arm3, ViewColors::arms[2]},
                                            {Paint::Target, ViewColors::world},    {Paint::BelowMargin, ViewColors::below_margin}};
  Paint best = Paint::Unknown;
  double best_distance = 30.0;  // out of 255 per channel: anything farther is no class
  if ((pixel - rgb(ViewColors::background)).norm() < 6.0) return Paint::Background;
  for (const auto& [paint, color] : lit) {
    const Eigen::Vector3d c = rgb(color);
    const double k = std::clamp(pixel.dot(c) / c.squaredNorm(), 0.4, 1.0);
    const double distance = (pixel - k * c).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = paint;
    }
  }
  return best;
}

// The most frequent class in the 3 x 3 pixels around a projection: one
// pixel of a closest-pair line or a trace must not decide.
Paint paintAt(const Image& image, const Eigen::Vector2d& p) {
  std::map<Paint, int> count;
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  for (int y = y0 - 1; y <= y0 + 1; ++y)
    for (int x = x0 - 1; x <= x0 + 1; ++x)
      if (x >= 0 && y >= 0 && x < image.width && y < image.height) ++count[classify(image.at(x, y))];
  Paint best = Paint::Unknown;
  int most = 0;
  for (const auto& [paint, n] : count)
    if (n > most) most = n, best = paint;
  return best;
}

struct Rendered {
  nlohmann::json status;
  Image image;
  std::string console;  // chromium's CONSOLE lines
};

class SrviewBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new TemporaryDirectory("srview_browser");
    const Model& model = testing::referenceRobot();
    // Two instants: the paper's stowed posture, then arm 1's first joint
    // turned by 60 deg (arm 1 swings away; the other arms stay).
    q0_ = testing::stowedState().q;
    q1_ = q0_;
    q1_[7 + model.arms[0].first_joint] += M_PI / 3.0;
    std::ostringstream csv;
    csv.precision(17);
    csv << "time";
    for (int j = 0; j < model.nj; ++j) csv << "," << model.bodies[model.joint_body[j]].name;
    csv << "\n";
    for (const auto& [t, q] : {std::pair{0.0, q0_}, std::pair{1.0, q1_}}) {
      csv << t;
      for (int j = 0; j < model.nj; ++j) csv << "," << q[7 + j];
      csv << "\n";
    }
    const std::string trajectory = directory_->write("swing.csv", csv.str());
    page_ = directory_->file("swing.html");
    srview_ = runCommand(SRW_APPS_DIR "/srview",
                         {SRW_DATA_DIR "/robots/he2013.yaml", "--trajectory", trajectory, "--start",
                          SRW_DATA_DIR "/states/paper_initial.yaml", "--target", SRW_DATA_DIR "/targets/reference.yaml",
                          "--output", page_},
                         directory_->path());
  }
  static void TearDownTestSuite() { delete directory_; }

  // One chromium run: DOM (status) and screenshot of the page at `hash`.
  static Rendered render(const std::string& name, const std::string& hash, const std::string& page = page_) {
    // Kept for a human to look at (build/tests/view/screenshots/).
    std::filesystem::create_directories(SRW_VIEW_SCREENSHOT_DIR);
    const std::string screenshot = std::string(SRW_VIEW_SCREENSHOT_DIR "/") + name + ".png";
    const testing::CommandResult run = runCommand(
        "chromium",
        {"--headless", "--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--enable-logging=stderr", "--v=0", "--window-size=" + std::to_string(kWidth) + "," + std::to_string(kHeight),
         "--dump-dom", "--screenshot=" + screenshot,
         // Its own profile: two of these run at once under ctest -j2.
         "--user-data-dir=" + directory_->file("profile_" + name),
         "file://" + page + "#size=" + std::to_string(kWidth) + "x" + std::to_string(kHeight) + "&ui=0&" + hash},
        directory_->path());
    Rendered out;
    EXPECT_EQ(run.exit_code, 0) << run.err;
    const std::smatch m = [&] {
      std::smatch match;
      static const std::regex status("<pre id=\"srview-status\">([^<]*)</pre>");
      std::regex_search(run.out, match, status);
      return match;
    }();
    EXPECT_FALSE(m.empty()) << "no status in the DOM:\n" << run.out.substr(0, 2000);
    if (!m.empty()) out.status = nlohmann::json::parse(m[1].str());
    std::istringstream err(run.err);
    for (std::string line; std::getline(err, line);)
      if (line.find(":CONSOLE") != std::string::npos) out.console += line + "\n";
    out.image = readPng(screenshot);
    return out;
  }

  static Vec3 toolPoint(const VecX& q, int arm) {
    const Model& model = testing::referenceRobot();
    Data data(model);
    forwardKinematics(model, data, q);
    return toolPose(model, data, arm).translation();
  }
  // A point on a link's capsule axis, `fraction` of the way from its start.
  static Vec3 linkPoint(const VecX& q, const std::string& body, double fraction) {
    const Model& model = testing::referenceRobot();
    Data data(model);
    forwardKinematics(model, data, q);
    int b = 0;
    while (model.bodies[b].name != body) ++b;
    const CollisionShape& s = model.bodies[b].collision.front();
    return data.p_IL[b] + data.R_IL[b] * (s.from + fraction * (s.to - s.from));
  }

  static void expectCleanPage(const Rendered& r) {
    EXPECT_EQ(r.status.value("ready", false), true) << r.status.dump();
    EXPECT_TRUE(r.status["errors"].empty()) << r.status["errors"].dump();
    EXPECT_EQ(r.console.find("Uncaught"), std::string::npos) << r.console;
    EXPECT_EQ(r.console.find("rror"), std::string::npos) << r.console;
    EXPECT_EQ(r.status["canvas"], nlohmann::json::array({kWidth, kHeight}));
    ASSERT_EQ(r.image.width, kWidth);
    ASSERT_EQ(r.image.height, kHeight);
  }

  static inline TemporaryDirectory* directory_ = nullptr;
  static inline std::string page_;
  static inline testing::CommandResult srview_;
  static inline VecX q0_, q1_;
};

TEST_F(SrviewBrowser, PageIsWrittenAndSelfContained) {
  ASSERT_EQ(srview_.exit_code, 0) << srview_.err;
  const std::string html = testing::readFile(page_);
  // No network and no other file: no src= or href= anywhere in the page's own markup.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("three.js r111"), std::string::npos);
}

// Bodies where the model puts them, seen by two cameras: from below-left
// (base, arm 1's and arm 3's tools, the target) and from the other side
// (arm 2's tool). The cameras were chosen so that those points are not
// hidden behind another body; the expected colours follow from the model.
TEST_F(SrviewBrowser, KnownPointsShowTheirBodiesColours) {
  ASSERT_EQ(srview_.exit_code, 0) << srview_.err;
  const Target target = loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml");
  const Vec3 base_centre = q0_.head<3>(), target_centre = target.X_IT * target.p_TBox;
  struct View {
    std::string name;
    Camera camera;
    std::vector<std::pair<Vec3, Paint>> points;
  };
  const std::vector<View> views = {
      {"left",
       {Vec3(-4.0, -7.0, 3.5), Vec3(1.2, 0.0, 0.0)},
       {{base_centre, Paint::Base},
        {toolPoint(q0_, 0), Paint::Arm1},
        {toolPoint(q0_, 2), Paint::Arm3},
        {target_centre, Paint::Target},
        {Vec3(1.2, 0.0, 3.2), Paint::Background}}},
      {"right",
       {Vec3(-4.0, 7.0, -3.5), Vec3(1.2, 0.0, 0.0)},
       {{base_centre, Paint::Base},
        {toolPoint(q0_, 1), Paint::Arm2},
        {target_centre, Paint::Target},
        {Vec3(1.2, 0.0, 2.4), Paint::Background}}},
  };
  for (const View& view : views) {
    SCOPED_TRACE(view.name);
    const Rendered r = render(view.name, "time=0&" + view.camera.urlParameters());
    expectCleanPage(r);
    for (const auto& [point, paint] : view.points) {
      const Eigen::Vector2d pixel = project(view.camera, point);
      ASSERT_TRUE(pixel.x() > 1 && pixel.y() > 1 && pixel.x() < kWidth - 2 && pixel.y() < kHeight - 2) << pixel.transpose();
      EXPECT_EQ(paintName(paintAt(r.image, pixel)), std::string(paintName(paint)))
          << "at " << point.transpose() << " (pixel " << pixel.transpose() << ": "
          << r.image.at(int(pixel.x()), int(pixel.y())).transpose() << ")";
    }
  }
}

// The slider moves the arms: at t = 1 s arm 1's link 3 has left the pixel
// it covered at t = 0 and covers the one the model puts it at now.
TEST_F(SrviewBrowser, SliderMovesTheArms) {
  ASSERT_EQ(srview_.exit_code, 0) << srview_.err;
  const Camera camera{Vec3(-4.0, -7.0, 3.5), Vec3(1.2, 0.0, 0.0)};
  const Rendered at0 = render("t0", "time=0&" + camera.urlParameters());
  const Rendered at1 = render("t1", "time=1&" + camera.urlParameters());
  expectCleanPage(at0);
  expectCleanPage(at1);
  EXPECT_EQ(at0.status["time"], 0.0);
  EXPECT_EQ(at1.status["time"], 1.0);
  const Eigen::Vector2d before = project(camera, linkPoint(q0_, "arm1/link3", 0.5));
  const Eigen::Vector2d after = project(camera, linkPoint(q1_, "arm1/link3", 0.5));
  ASSERT_GT((before - after).norm(), 20.0) << "the swing must move the link on screen";
  EXPECT_EQ(paintName(paintAt(at0.image, before)), std::string("arm1"));
  EXPECT_NE(paintName(paintAt(at1.image, before)), std::string("arm1"));
  EXPECT_EQ(paintName(paintAt(at1.image, after)), std::string("arm1"));
  const Eigen::Vector3d p0 = at0.image.at(int(before.x()), int(before.y()));
  const Eigen::Vector3d p1 = at1.image.at(int(before.x()), int(before.y()));
  EXPECT_GT((p0 - p1).norm(), 30.0);
}

// A frame's world_motion moves the world objects (a captured target that
// drifts, srexec --view): the reference target box lifted by 2 m at t = 1 s
// covers the pixel where the displacement puts its centre, and no longer
// the one it covered as given.
TEST_F(SrviewBrowser, WorldMotionMovesTheTarget) {
  const Target target = loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml");
  ViewScene scene;
  scene.samples.time = {0.0, 1.0};
  scene.samples.q = {q0_, q0_};
  scene.world.push_back(targetWorldObject(target));
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = Vec3(0.0, 0.0, 2.0);
  scene.world_motion = {Eigen::Isometry3d::Identity(), lift};
  const std::string page = directory_->file("moving.html");
  std::ofstream(page) << viewPage(testing::referenceRobot(), scene).html;
  const Camera camera{Vec3(-4.0, -7.0, 3.5), Vec3(1.2, 0.0, 0.0)};
  const Rendered r = render("moved", "time=1&" + camera.urlParameters(), page);
  expectCleanPage(r);
  EXPECT_EQ(r.status["time"], 1.0);
  const Vec3 given = target.X_IT * target.p_TBox;
  const Eigen::Vector2d before = project(camera, given), after = project(camera, lift * given);
  ASSERT_GT((before - after).norm(), 20.0);
  ASSERT_TRUE(after.x() > 1 && after.y() > 1 && after.x() < kWidth - 2 && after.y() < kHeight - 2);
  EXPECT_EQ(paintName(paintAt(r.image, after)), std::string(paintName(Paint::Target)));
  EXPECT_NE(paintName(paintAt(r.image, before)), std::string(paintName(Paint::Target)));
}

// Bodies closer than the margin to some other body turn red. With a 1.2 m
// margin at the stowed posture the base (0.055 m from arm 1's link 2) is
// below it and the target (over 1.6 m from everything) is not, as the
// collision library says independently of the page.
TEST_F(SrviewBrowser, BodiesBelowTheMarginAreRed) {
  const double margin = 1.2;
  const std::string state_page = directory_->file("stowed.html");
  const testing::CommandResult written = runCommand(
      SRW_APPS_DIR "/srview",
      {SRW_DATA_DIR "/robots/he2013.yaml", "--state", SRW_DATA_DIR "/states/paper_initial.yaml", "--target",
       SRW_DATA_DIR "/targets/reference.yaml", "--margin", std::to_string(margin), "--output", state_page},
      directory_->path());
  ASSERT_EQ(written.exit_code, 0) << written.err;
  const Model& model = testing::referenceRobot();
  const Target target = loadTargetFile(SRW_DATA_DIR "/targets/reference.yaml");
  const CollisionModel cm(model, {targetWorldObject(target)});
  CollisionData cd(cm);
  updatePlacements(cm, cd, q0_);
  double base_clearance = INFINITY, target_clearance = INFINITY;
  for (int p = 0; p < static_cast<int>(cm.pairs().size()); ++p) {
    const double d = pairDistance(cm, cd, p).distance;
    for (int o : {cm.pairs()[p].first, cm.pairs()[p].second}) {
      if (cm.objects()[o].name == "base") base_clearance = std::min(base_clearance, d);
      if (cm.objects()[o].name == target.name) target_clearance = std::min(target_clearance, d);
    }
  }
  ASSERT_LT(base_clearance, margin);
  ASSERT_GT(target_clearance, margin);

  const std::string saved_page = page_;
  page_ = state_page;
  const Camera camera{Vec3(-4.0, -7.0, 3.5), Vec3(1.2, 0.0, 0.0)};
  const Rendered r = render("below_margin", camera.urlParameters());
  page_ = saved_page;
  expectCleanPage(r);
  EXPECT_EQ(paintName(paintAt(r.image, project(camera, q0_.head<3>()))), std::string("below-margin"));
  EXPECT_EQ(paintName(paintAt(r.image, project(camera, target.X_IT * target.p_TBox))), std::string("target"));
}

}  // namespace
}  // namespace srw
