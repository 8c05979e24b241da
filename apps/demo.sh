#!/usr/bin/env bash
# `make demo`: the workbench's main job on the shipped data. Called by the
# Makefile after the build: apps/demo.sh BUILD_DIR OUTPUT_DIR.
set -euo pipefail
build=${1:-build}
out=${2:-out}
bin="$build/apps"
mkdir -p "$out"

echo "== the reference robot (data/robots/he2013.yaml)"
"$bin/srmodel" data/robots/he2013.yaml
"$bin/srmodel" data/robots/he2013.yaml --export-mjcf "$out/he2013.xml" --export-urdf "$out/he2013.urdf"
"$bin/srmodel" data/robots/he2013.yaml --state data/states/paper_initial.yaml > "$out/paper_initial_dynamics.json.tmp"
mv "$out/paper_initial_dynamics.json.tmp" "$out/paper_initial_dynamics.json"

echo
echo "== free drift from the paper's initial posture, arm 1 unfolding, base uncontrolled"
"$bin/srmodel" data/robots/he2013.yaml --state data/states/drift_demo.yaml --drift 20 --output "$out/drift"

echo
echo "== the paper's simulation (section 3): Lyapunov tracking law on the full nonlinear plant"
"$bin/srexec" data/scenarios/paper.yaml --output "$out/paper"

echo
echo "== the same manoeuvre with the gains and command shaping srtune found (data/tuning/paper_shaped_gains.yaml)"
"$bin/srexec" data/scenarios/paper_tuned.yaml --output "$out/paper_tuned"

echo
echo "== capture planning: the reference target, free base (OMPL + Ipopt), then executed on the full plant"
"$bin/srplan" data/targets/capture_reference.yaml --robot data/robots/he2013.yaml \
  --start data/states/paper_initial.yaml --output "$out/capture" --view
"$bin/srexec" "$out/capture/execute.yaml" --output "$out/capture_run" --view-target data/targets/capture_reference.yaml
echo "-- the executed motion (base moving as simulated), checked continuously at the plan's 0.02 m margin"
"$bin/srclear" data/robots/he2013.yaml --trajectory "$out/capture_run/history.csv" \
  --target data/targets/capture_reference.yaml --margin 0.02

echo
echo "== after the grasp: the reference cube tumbling at 3.5 deg/s, captured by three arms and detumbled"
"$bin/srexec" data/scenarios/capture_detumble.yaml --output "$out/capture_detumble"

echo
echo "== approach, capture, detumble: srplan's trajectory flown on the full plant, the grasps closing one by one"
"$bin/srexec" data/scenarios/capture_approach.yaml --output "$out/capture_approach" --view

echo
echo "== a Monte-Carlo campaign of the reference capture: 12 samples of data/campaigns/reference_capture.yaml"
echo "   (target 5 cm / 2 deg / 10 % mass, sensor noise 1e-4 rad, torque scale 2 %, delay 0-2 periods),"
echo "   each planned, executed on the full plant and verified, on worker processes"
rm -rf "$out/campaign"
"$bin/srcampaign" data/campaigns/reference_capture.yaml --samples 12 --output "$out/campaign"

echo
echo "== arm-arm clearance of the paper's initial posture, reference target present"
"$bin/srclear" data/robots/he2013.yaml --state data/states/paper_initial.yaml --target data/targets/reference.yaml

echo
echo "demo: results in $out/:"
echo "  he2013.xml, he2013.urdf          the model for MuJoCo and URDF tools"
echo "  paper_initial_dynamics.json      M, Q_N, momenta, energy and tool poses at the paper's initial state"
echo "  drift/                           free-drift time history, conservation figures and plots"
echo "  paper/                           history.csv, summary.json and plots: paper figs 2-5 (attitude.png,"
echo "                                   arm1_joints_1_3_5.png, base_torque.png, arm1_joint_torques.png),"
echo "                                   lyapunov.png, error_log.png"
echo "  paper_tuned/                     the same with the tuned gains and command shaping (settles in 4.35 s)"
echo "  capture/                         the capture plan: trajectory.csv, report.json, plots, execute.yaml"
echo "  capture_run/                     the plan executed by srexec on the full nonlinear plant"
echo "  capture_detumble/                the tumbling cube captured and detumbled: history.csv, summary.json, plots"
echo "  capture_approach/                the approach along the plan, the grasps closing one by one, the detumble"
echo "                                   (view.html: the robot and the target moving, before and after the capture)"
echo "  campaign/                        the campaign: summary.md (success rate and Wilson interval, worst samples,"
echo "                                   sensitivities), summary.json, records.jsonl, plots/*.png"
echo "  capture/view.html                the plan in 3D, capture_run/view.html the executed capture: open them"
echo "                                   in a browser (self-contained, offline; play, slider, orbit/pan/zoom)"
