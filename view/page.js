// srview's page script: builds the three.js scene from the inlined data
// (script#srview-data, JSON written by view/scene_view.cpp) and plays it.
// Frames: the inertial frame I is the scene's world frame, z up on screen.
// Parameters in the URL's hash (#time=1.5&camera=...), for links and tests:
//   time=T            start at the instant nearest T [s] (set through the slider)
//   camera=px,py,pz,tx,ty,tz   camera position and look-at point in I [m]
//   up=ux,uy,uz       camera up vector in I (default 0,0,1)
//   fov=DEG           vertical field of view (default 40)
//   size=WxH          fixed canvas size in pixels (default: the window)
//   probe=x,y;x,y...  after the first render, read these canvas pixels
//                     (x right, y down from the top-left) into the status
//   bench=N           render N timeline steps and report frames per second
//   play=1, speed=S   start playing, at S times real time
//   ui=0              hide the text panel and the control bar (screenshots
//                     whose pixels are all the scene's)
// The page writes its state as JSON into pre#srview-status (hidden):
// ready, errors, warnings, time, frame, canvas, camera, probe, fps.
(function () {
  'use strict';
  var status = window.srviewStatus;
  var data = JSON.parse(document.getElementById('srview-data').textContent);
  var params = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    if (!kv) return;
    var i = kv.indexOf('=');
    params[decodeURIComponent(i < 0 ? kv : kv.slice(0, i))] = i < 0 ? '' : decodeURIComponent(kv.slice(i + 1));
  });
  function numbers(text, count) {
    var v = text.split(',').map(Number);
    if (v.length !== count || v.some(function (x) { return !isFinite(x); }))
      throw new Error('srview: bad URL parameter "' + text + '": expected ' + count + ' numbers');
    return v;
  }
  function writeStatus() {
    document.getElementById('srview-status').textContent = JSON.stringify(status);
  }

  if (params.ui === '0') {
    document.getElementById('srview-panel').style.display = 'none';
    document.getElementById('srview-bar').style.display = 'none';
  }

  // Renderer and camera.
  var fixedSize = null;
  if (params.size) {
    var m = /^(\d+)x(\d+)$/.exec(params.size);
    if (!m) throw new Error('srview: bad size "' + params.size + '": expected WxH');
    fixedSize = [Number(m[1]), Number(m[2])];
  }
  function canvasSize() { return fixedSize || [window.innerWidth, window.innerHeight]; }
  var renderer = new THREE.WebGLRenderer({ antialias: !fixedSize, preserveDrawingBuffer: true });
  renderer.setPixelRatio(fixedSize ? 1 : (window.devicePixelRatio || 1));
  renderer.setSize(canvasSize()[0], canvasSize()[1]);
  document.getElementById('srview-canvas').appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(data.colors.background);
  var fov = params.fov ? Number(params.fov) : data.camera.fov_deg;
  var camera = new THREE.PerspectiveCamera(fov, canvasSize()[0] / canvasSize()[1], 0.05, 500);
  camera.up.fromArray(params.up ? numbers(params.up, 3) : data.camera.up);
  var cam = params.camera ? numbers(params.camera, 6) : data.camera.position.concat(data.camera.look_at);
  camera.position.set(cam[0], cam[1], cam[2]);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.set(cam[3], cam[4], cam[5]);
  controls.update();
  // A headlight: white ambient plus a white light from the camera. Their sum
  // is 1, so a lit surface keeps its colour's hue (the test reads it).
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  var headlight = new THREE.DirectionalLight(0xffffff, 0.55);
  scene.add(headlight);
  scene.add(headlight.target);

  // Bodies from the collision geometry: one group per body, shapes in the
  // body frame; world objects (the target) in one group that a frame's
  // world_motion (a rigid displacement in I) moves, fixed without one.
  function material(color) { return new THREE.MeshLambertMaterial({ color: color }); }
  function alongY(mesh, from, to) {  // three's cylinders run along y
    var a = new THREE.Vector3().fromArray(from), b = new THREE.Vector3().fromArray(to);
    var d = b.clone().sub(a), length = d.length();
    mesh.position.copy(a).add(b).multiplyScalar(0.5);
    if (length > 0) mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.divideScalar(length));
    return length;
  }
  var bodyGroups = data.bodies.map(function () {
    var g = new THREE.Group();
    g.matrixAutoUpdate = true;
    scene.add(g);
    return g;
  });
  var worldGroup = new THREE.Group();
  scene.add(worldGroup);
  var objectMaterials = data.objects.map(function (o) {
    var mat = material(o.color);
    var parent = o.body >= 0 ? bodyGroups[o.body] : worldGroup;
    var node;
    if (o.type === 'capsule') {
      node = new THREE.Group();
      var a = new THREE.Vector3().fromArray(o.from), b = new THREE.Vector3().fromArray(o.to);
      var cyl = new THREE.Mesh(new THREE.CylinderBufferGeometry(o.radius, o.radius, 1, 24, 1, true), mat);
      var l = alongY(cyl, o.from, o.to);
      cyl.scale.set(1, Math.max(l, 1e-6), 1);
      node.add(cyl);
      [a, b].forEach(function (p) {
        var s = new THREE.Mesh(new THREE.SphereBufferGeometry(o.radius, 24, 16), mat);
        s.position.copy(p);
        node.add(s);
      });
    } else if (o.type === 'cylinder') {
      node = new THREE.Mesh(new THREE.CylinderBufferGeometry(o.radius, o.radius, o.length, 48), mat);
      var half = new THREE.Vector3().fromArray(o.axis).multiplyScalar(o.length / 2);
      var c = new THREE.Vector3().fromArray(o.center);
      alongY(node, c.clone().sub(half).toArray(), c.clone().add(half).toArray());
    } else if (o.type === 'box') {
      node = new THREE.Mesh(new THREE.BoxBufferGeometry(o.size[0], o.size[1], o.size[2]), mat);
      node.position.fromArray(o.center);
      node.quaternion.set(o.quaternion[1], o.quaternion[2], o.quaternion[3], o.quaternion[0]);
    } else {
      node = new THREE.Mesh(new THREE.SphereBufferGeometry(o.radius, 24, 16), mat);
      node.position.fromArray(o.center);
    }
    parent.add(node);
    return mat;
  });

  // Frames: the inertial frame, and each handle's grasp and pre-grasp frames.
  // The handles' frames move with the world objects (the target).
  function triad(length, pose, parent) {
    var axes = new THREE.AxesHelper(length);
    if (pose) {
      axes.position.fromArray(pose.position);
      axes.quaternion.set(pose.quaternion[1], pose.quaternion[2], pose.quaternion[3], pose.quaternion[0]);
    }
    parent.add(axes);
    return axes;
  }
  var frameNodes = [triad(data.inertial_axis_length, null, scene)];
  data.frames.forEach(function (f) { frameNodes.push(triad(f.kind === 'grasp' ? 0.25 : 0.15, f, worldGroup)); });

  // Tool traces over the whole history, one line per arm in its colour.
  var frames = data.frames_data;
  var traces = data.arms.map(function (arm, a) {
    var points = new Float32Array(frames.length * 3);
    frames.forEach(function (f, k) { for (var i = 0; i < 3; ++i) points[3 * k + i] = f.tools[3 * a + i]; });
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(points, 3));
    var line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: arm.color }));
    scene.add(line);
    return line;
  });

  // The closest pair of each category: a segment between its witness points.
  var closestLines = data.categories.map(function (c) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
    var line = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: c.color }));
    scene.add(line);
    return line;
  });

  // Timeline.
  var slider = document.getElementById('srview-slider');
  slider.max = String(frames.length - 1);
  var current = 0, playing = false, speed = params.speed ? Number(params.speed) : 1, playTime = 0;
  var colorByClearance = true;
  var red = new THREE.Color(data.colors.below_margin);
  function fmt(x, digits) { return x === null ? '-' : x.toFixed(digits); }
  function showFrame(k) {
    current = k;
    var f = frames[k];
    data.bodies.forEach(function (b, i) {
      var p = f.poses.slice(7 * i, 7 * i + 7);
      bodyGroups[i].position.set(p[0], p[1], p[2]);
      bodyGroups[i].quaternion.set(p[4], p[5], p[6], p[3]);
    });
    if (f.world_motion) {
      var m = f.world_motion;
      worldGroup.position.set(m[0], m[1], m[2]);
      worldGroup.quaternion.set(m[4], m[5], m[6], m[3]);
    }
    data.objects.forEach(function (o, i) {
      var below = colorByClearance && f.clearance[i] !== null && f.clearance[i] < data.margin;
      objectMaterials[i].color.set(below ? red : new THREE.Color(o.color));
    });
    var text = ['t = ' + fmt(f.time, 3) + ' s  (frame ' + (k + 1) + ' / ' + frames.length + ')',
                'base attitude roll, pitch, yaw: ' + f.base_rpy_deg.map(function (x) { return fmt(x, 3); }).join(', ') + ' deg'];
    data.categories.forEach(function (c, i) {
      var cp = f.closest[i], pos = closestLines[i].geometry.attributes.position;
      closestLines[i].visible = cp !== null;
      if (cp === null) return;
      for (var j = 0; j < 6; ++j) pos.array[j] = cp.points[j];
      pos.needsUpdate = true;
      text.push(c.name + ': ' + fmt(cp.distance, 4) + ' m  ' + data.pair_names[cp.pair] +
                (cp.distance < data.margin ? '  BELOW MARGIN' : ''));
    });
    data.arms.forEach(function (arm, a) {
      var e = f.tool_errors ? f.tool_errors[a] : null;
      var p = f.tools.slice(3 * a, 3 * a + 3).map(function (x) { return fmt(x, 3); }).join(', ');
      text.push(arm.name + ' tool at [' + p + '] m' +
                (e ? '; to grasp ' + fmt(e[0], 4) + ' m, ' + fmt(e[1] * 180 / Math.PI, 2) + ' deg' : ''));
    });
    document.getElementById('srview-text').textContent = text.join('\n');
    slider.value = String(k);
    status.time = f.time;
    status.frame = k;
  }
  function nearestFrame(t) {
    var best = 0;
    frames.forEach(function (f, k) { if (Math.abs(f.time - t) < Math.abs(frames[best].time - t)) best = k; });
    return best;
  }
  function render() {
    headlight.position.copy(camera.position);
    headlight.target.position.copy(controls.target);
    renderer.render(scene, camera);
  }
  slider.addEventListener('input', function () { showFrame(Number(slider.value)); playTime = frames[current].time; render(); });
  var playButton = document.getElementById('srview-play');
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'pause' : 'play';
    if (on && current === frames.length - 1) playTime = frames[0].time;
  }
  playButton.addEventListener('click', function () { setPlaying(!playing); });
  var speedSelect = document.getElementById('srview-speed');
  speedSelect.value = String(speed);
  speedSelect.addEventListener('change', function () { speed = Number(speedSelect.value); });
  document.getElementById('srview-clearance').addEventListener('change', function (e) {
    colorByClearance = e.target.checked; showFrame(current); render();
  });
  document.getElementById('srview-frames').addEventListener('change', function (e) {
    frameNodes.forEach(function (n) { n.visible = e.target.checked; });
    traces.forEach(function (n) { n.visible = e.target.checked; });
    render();
  });
  // Views along the axes of I, at the current distance from the look-at point.
  Array.prototype.forEach.call(document.querySelectorAll('[data-view]'), function (button) {
    button.addEventListener('click', function () {
      var v = button.getAttribute('data-view').split(',').map(Number);
      var d = camera.position.distanceTo(controls.target);
      camera.up.set(v[3], v[4], v[5]);
      camera.position.copy(controls.target).add(new THREE.Vector3(v[0], v[1], v[2]).multiplyScalar(d));
      controls.update();
      render();
    });
  });
  window.addEventListener('resize', function () {
    if (fixedSize) return;
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });
  controls.addEventListener('change', render);

  var last = null;
  function tick(now) {
    if (playing && last !== null) {
      playTime += speed * (now - last) / 1000;
      var end = frames[frames.length - 1].time;
      if (playTime >= end) { playTime = end; setPlaying(false); }
      var k = current;
      while (k + 1 < frames.length && frames[k + 1].time <= playTime) ++k;
      while (k > 0 && frames[k].time > playTime) --k;
      if (k !== current) { showFrame(k); render(); }
    }
    last = now;
    requestAnimationFrame(tick);
  }

  // First frame, through the slider as a user would move it.
  slider.value = String(params.time !== undefined ? nearestFrame(Number(params.time)) : 0);
  slider.dispatchEvent(new Event('input'));
  status.canvas = [renderer.domElement.width, renderer.domElement.height];
  status.camera = { position: camera.position.toArray(), look_at: controls.target.toArray(), up: camera.up.toArray(), fov_deg: camera.fov };
  if (params.probe) {
    var gl = renderer.getContext(), pixel = new Uint8Array(4), height = renderer.domElement.height;
    status.probe = params.probe.split(';').map(function (xy) {
      var p = numbers(xy, 2);
      gl.readPixels(p[0], height - 1 - p[1], 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);  // GL's rows run bottom-up
      return Array.from(pixel);
    });
  }
  if (params.bench) {
    // Playback throughput: step the timeline and render, finishing each frame.
    var n = Number(params.bench), gl2 = renderer.getContext(), t0 = performance.now();
    for (var i = 0; i < n; ++i) { showFrame(i % frames.length); render(); gl2.finish(); }
    status.fps = n / ((performance.now() - t0) / 1000);
    status.bench_frames = n;
    showFrame(Number(slider.value)); render();
  }
  if (params.play === '1') setPlaying(true);
  status.ready = true;
  writeStatus();
  requestAnimationFrame(tick);
})();
