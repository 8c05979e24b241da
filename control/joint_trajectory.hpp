#pragma once
// Moved to core/ (collision/ and planning/ read trajectories too). This
// forwarding header goes once every includer is updated.
#include "core/joint_trajectory.hpp"
