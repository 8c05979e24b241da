#pragma once
/// @file
/// A self-contained HTML page showing a robot's motion in 3D (srview, and the
/// `--view` options of srplan and srexec): one file that works offline,
/// opened from disk with no server.
///
/// What the page holds. three.js (and its OrbitControls) from Debian's
/// `libjs-three` (r111 on Debian 12), inlined; the page script
/// (view/page.js); the scene as JSON: every collision object of the robot
/// and its world (capsules, cylinders, boxes, spheres, in their body frames),
/// the grasp and pre-grasp frames of the handles, and per kept instant the
/// pose of every body in I, the tool points, the closest pair of each
/// category (distance and witness points), each object's clearance (its
/// smallest distance over its checked pairs: below the margin it is drawn
/// red), the base attitude and, with handles, each tool's error to its grasp.
///
/// Decimation. At most `ViewOptions::max_frames` instants are kept: every
/// s-th sample (s = ceil(samples / max_frames)), the first and the last, and
/// the instant where each category's distance, and the overall distance,
/// is smallest over the whole history (clearance is computed at every
/// sample first, so a closest approach is never decimated away). Numbers are
/// rounded to 1e-5 (m, unit quaternion components), distances to 1e-5 m.
///
/// Frames: everything in the inertial frame I; the page's world frame is I
/// with z up on screen.
#include <optional>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "collision/trajectory_clearance.hpp"
#include "core/model.hpp"

namespace srw {

/// A handle's frames to draw, and to measure a tool's error against.
struct ViewGrasp {
  int arm = -1;                                                    ///< arm index
  Eigen::Isometry3d X_IG = Eigen::Isometry3d::Identity();          ///< grasp frame in I
  Eigen::Isometry3d X_IPreGrasp = Eigen::Isometry3d::Identity();   ///< pre-grasp frame in I
};

/// The camera the page opens with (the URL's `#camera=` overrides it).
struct ViewCamera {
  Vec3 position{-6.0, -9.0, 5.0};  ///< in I [m]
  Vec3 look_at{1.2, 0.0, 0.0};     ///< in I [m]
  Vec3 up = Vec3::UnitZ();
  double fov_deg = 40.0;           ///< vertical field of view
};

/// What to show.
struct ViewScene {
  std::string title = "srview";
  ConfigurationSamples samples;           ///< at least one instant (q of size nq)
  std::vector<WorldObject> world;         ///< e.g. the target's box
  std::vector<ViewGrasp> grasps;          ///< at most one per arm
  /// Empty: the world objects and grasp frames stay where they are given.
  /// Else one rigid displacement D per sample (in I: the pose at the sample
  /// is D X, X as given), which moves every world object and grasp frame
  /// together: a target that drifts and then is carried by the grasp. The
  /// page gets D per kept frame (`world_motion`: position, quaternion
  /// w x y z). Clearance and tool errors are computed against the objects
  /// and grasp frames as given (not moved): say so where it matters.
  std::vector<Eigen::Isometry3d> world_motion;
  CollisionModelOptions collision_options;
  double margin = 0.02;                   ///< clearance below which bodies turn red [m]
};

struct ViewOptions {
  int max_frames = 1500;  ///< instants kept in the page (decimation above), >= 2
  ViewCamera camera;
  /// Folder holding three.min.js and examples/js/controls/OrbitControls.js;
  /// empty: threeJsDirectory().
  std::string three_js_directory;
};

struct ViewPage {
  std::string html;
  int samples = 0;         ///< instants in the history
  int frames = 0;          ///< instants kept in the page
  std::string three_revision;  ///< three.js's REVISION, e.g. "111"
};

/// Where three.js is: $SRW_THREE_JS_DIR when set, else the folder CMake found
/// at configure time (Debian: /usr/share/javascript/three), else the Debian
/// folder. Throws std::runtime_error naming the folders tried and the
/// package (libjs-three) when three.min.js is in none of them.
std::string threeJsDirectory();

/// The sample indices kept by the decimation above, ascending.
/// `must_keep`: indices kept whatever the stride.
std::vector<int> decimatedSamples(int samples, int max_frames, const std::vector<int>& must_keep);

/// Moves the base of every sample so that the system centre of mass stays
/// where it is at the first sample: free flight with zero linear momentum
/// and no external force (a plan's trajectory.csv gives the base attitude,
/// not its position; the planner's relation p_IB = c_I - R_IB c_B(q)).
/// Attitudes and joints are kept. The whole robot translates rigidly with
/// its base, so each sample is shifted by c(first) - c(sample).
void keepCentreOfMassFixed(const Model& model, ConfigurationSamples& samples);

/// Builds the page. Throws std::invalid_argument for an empty history or
/// configurations of the wrong size, std::runtime_error when three.js is
/// missing.
ViewPage viewPage(const Model& model, const ViewScene& scene, const ViewOptions& options = {});

/// The scene's colours (0xRRGGBB), fixed so that tests and users can tell the
/// bodies apart: background, base, per arm (cycled), world objects, and the
/// colour of a body below the margin.
struct ViewColors {
  static constexpr unsigned background = 0x10141c;
  static constexpr unsigned base = 0xb4b4b4;
  static constexpr unsigned arms[3] = {0x3c78ff, 0x3cc850, 0xc850dc};
  static constexpr unsigned world = 0xe6b41e;
  static constexpr unsigned below_margin = 0xff1e1e;
  static unsigned arm(int index) { return arms[index % 3]; }
};

}  // namespace srw
