#pragma once
/// @file
/// The view page of a history with its target, shared by srview, srplan
/// --view and srexec --view: the target's box and, when the file has
/// handles (a capture target), their grasp and pre-grasp frames.
#include <string>

#include "collision/target_file.hpp"
#include "core/yaml_field.hpp"
#include "planning/capture_target.hpp"
#include "view/scene_view.hpp"

namespace srw::apps {

/// `target_file` may be empty (no target). Throws InputError for a bad file.
inline ViewScene captureViewScene(const Model& model, ConfigurationSamples samples, const std::string& target_file,
                                  double margin, const std::string& title) {
  ViewScene scene;
  scene.title = title;
  scene.margin = margin;
  scene.samples = std::move(samples);
  if (target_file.empty()) return scene;
  scene.world.push_back(targetWorldObject(loadTargetFile(target_file)));
  if (loadYamlFile(target_file).optional("handles")) {
    const CaptureTarget target = loadCaptureTarget(model, target_file);
    for (const Handle& handle : target.handles)
      scene.grasps.push_back({handle.arm, target.graspPose(handle), target.preGraspPose(handle)});
  }
  return scene;
}

}  // namespace srw::apps
