#pragma once
/// @file
/// A capture target's handles as the view's grasp frames (srview, srplan).
#include <vector>

#include "planning/capture_target.hpp"
#include "view/scene_view.hpp"

namespace srw::apps {

inline std::vector<ViewGrasp> viewGrasps(const CaptureTarget& target) {
  std::vector<ViewGrasp> grasps;
  for (const Handle& handle : target.handles)
    grasps.push_back({handle.arm, target.graspPose(handle), target.preGraspPose(handle)});
  return grasps;
}

}  // namespace srw::apps
