// findpath's replay of a run in 3D, on the run's page: the samples of replay/data.js drawn with
// three.js r111 (Debian's libjs-three, the classic global THREE), as render draws them. Its state
// is on window.findpathReplay, for the tests and the benchmark to read.
(function () {
  'use strict';
  var root = document.getElementById('replay');
  var data = window.findpathReplayData;
  if (!root) return;
  if (!window.THREE || !THREE.OrbitControls || !data) {
    root.insertAdjacentHTML('beforeend', '<p class="missing">The replay could not start: ' +
      (!window.THREE ? 'three.js' : !data ? 'its data (replay/data.js)' : 'OrbitControls') +
      ' did not load.</p>');
    return;
  }
  var M = data.meta, n = M.objects, S = M.times.length, times = M.times;
  var few = !M.crowd;

  // Samples, decoded when first needed (a few kept): x, y, z of each object, then the speeds,
  // then |u|.
  var cache = new Map();
  function sample(k) {
    var f = cache.get(k);
    if (f) return f;
    var bin = atob(data.frames[k]), bytes = new Uint8Array(bin.length);
    for (var j = 0; j < bin.length; ++j) bytes[j] = bin.charCodeAt(j);
    f = new Uint16Array(bytes.buffer);
    if (cache.size >= 24) cache.delete(cache.keys().next().value);
    cache.set(k, f);
    return f;
  }
  function coord(f, i, a) { return M.lo[a] + f[3 * i + a] * M.step[a]; }
  function sampleBefore(t) {
    var lo = 0, hi = S - 1;
    if (t >= times[hi]) return hi;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  // The scene, lit from the camera.
  var canvas = document.createElement('canvas');
  var width = 960, height = M.poster ? Math.round(960 * M.poster.height / M.poster.width) : 540;
  canvas.style.width = width + 'px';
  canvas.style.height = height + 'px';
  canvas.id = 'replay-canvas';
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: few,
                                         preserveDrawingBuffer: true });
  } catch (e) {
    root.insertAdjacentHTML('beforeend', '<p class="missing">The replay needs WebGL, which this ' +
                            'browser did not give: ' + e.message + '</p>');
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height, false);
  renderer.setClearColor(0xffffff, 1);
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(35, width / height, 0.01, 1000);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  var light = new THREE.DirectionalLight(0xffffff, 0.7);
  light.position.set(0.3, 0.5, 1);
  camera.add(light);

  function rgb(c) { return new THREE.Color(c[0], c[1], c[2]); }
  var grey = new THREE.Color(0.55, 0.55, 0.58);
  var detail = n <= 40 ? [32, 16] : n <= 2000 ? [16, 10] : n <= 20000 ? [10, 6] : [6, 4];
  var unitSphere = new THREE.SphereBufferGeometry(1, detail[0], detail[1]);
  function ball(center, radius, colour, opacity) {
    var m = new THREE.Mesh(unitSphere, new THREE.MeshLambertMaterial({
      color: colour, transparent: opacity < 1, opacity: opacity, depthWrite: opacity >= 1 }));
    m.position.set(center[0], center[1], center[2]);
    m.scale.setScalar(radius);
    scene.add(m);
    return m;
  }

  // Fixed obstacles, and the mesh obstacles' triangles.
  M.spheres.forEach(function (s) { ball(s.center, s.radius, grey, 0.9); });
  M.meshes.forEach(function (m) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
    g.setIndex(m.triangles);
    g.computeVertexNormals();
    scene.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({
      color: rgb(m.colour), side: THREE.DoubleSide })));
  });

  // Where each object started and its target, as the poster shows them (a few objects only: a
  // crowd's colours say how far each is from its own).
  var first = sample(0), start = new Float64Array(3 * n), colours = [];
  for (var i = 0; i < n; ++i) {
    for (var a = 0; a < 3; ++a) start[3 * i + a] = coord(first, i, a);
    colours.push(few ? rgb(M.colours[i % M.colours.length]) : new THREE.Color());
  }
  if (few) {
    for (i = 0; i < n; ++i) {
      ball([M.targets[3 * i], M.targets[3 * i + 1], M.targets[3 * i + 2]], M.targetRadii[i],
           colours[i], 0.28);
      ball([start[3 * i], start[3 * i + 1], start[3 * i + 2]], M.radii[i], colours[i], 0.45);
    }
  }

  // The objects: one instanced sphere each, in render's colours (a per-instance colour
  // attribute read by three's vertex colours). A crowd's are drawn as shaded discs, one point
  // each (SwiftShader draws 10,000 spheres of triangles at a few frames a second), and its
  // instanced spheres, not drawn, are placed only to be picked.
  var objects = new THREE.InstancedMesh(unitSphere.clone(), new THREE.MeshLambertMaterial({
    vertexColors: THREE.VertexColors }), n);
  var colourArray = new Float32Array(3 * n);
  var instanceColour = new THREE.InstancedBufferAttribute(colourArray, 3);
  objects.geometry.setAttribute('color', instanceColour);
  objects.frustumCulled = false;
  objects.material.visible = few;
  scene.add(objects);
  var dots = null;
  if (!few) {
    var dg = new THREE.BufferGeometry();
    dg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    var dotColour = new THREE.BufferAttribute(colourArray, 3);
    dg.setAttribute('colour', dotColour);
    dg.setAttribute('radius', new THREE.BufferAttribute(new Float32Array(M.radii), 1));
    dots = new THREE.Points(dg, new THREE.ShaderMaterial({
      uniforms: { viewportHeight: { value: height * renderer.getPixelRatio() } },
      vertexShader: [
        'attribute vec3 colour;', 'attribute float radius;', 'uniform float viewportHeight;',
        'varying vec3 vColour;',
        'void main() {',
        '  vec4 mv = modelViewMatrix * vec4(position, 1.0);',
        '  gl_Position = projectionMatrix * mv;',
        '  gl_PointSize = radius * projectionMatrix[1][1] * viewportHeight / max(-mv.z, 1e-6);',
        '  vColour = colour;',
        '}'].join('\n'),
      fragmentShader: [
        'varying vec3 vColour;',
        'void main() {',
        '  vec2 q = gl_PointCoord * 2.0 - 1.0;',
        '  float rr = dot(q, q);',
        '  if (rr > 1.0) discard;',
        '  vec3 normal = vec3(q.x, -q.y, sqrt(1.0 - rr));',
        '  float lit = max(dot(normal, normalize(vec3(0.3, 0.5, 1.0))), 0.0);',
        '  gl_FragColor = vec4(vColour * (0.45 + 0.7 * lit), 1.0);',
        '}'].join('\n')
    }));
    dots.frustumCulled = false;
    scene.add(dots);
  }
  // The limits: an object within 1% of its max_speed is ringed in black, one whose |u| is within
  // 1% of its max_acceleration in magenta (inside the black where both), a ring of 1.5 radii
  // and at least 8 pixels, drawn as a point each and over everything, so that one deep in a
  // crowd shows too.
  var kNear = 0.01, limited = M.maxSpeed.length > 0;
  var limitColours = { speed: [0.05, 0.05, 0.05], acceleration: [0.9, 0.0, 0.9] };
  var limitMarks = null, limitKind = new Float32Array(n);
  if (limited) {
    var lg = new THREE.BufferGeometry();
    lg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    lg.setAttribute('radius', new THREE.BufferAttribute(new Float32Array(M.radii), 1));
    lg.setAttribute('kind', new THREE.BufferAttribute(limitKind, 1));
    limitMarks = new THREE.Points(lg, new THREE.ShaderMaterial({
      uniforms: { viewportHeight: { value: height * renderer.getPixelRatio() },
                  minimum: { value: 16 * renderer.getPixelRatio() },
                  speedColour: { value: new THREE.Vector3().fromArray(limitColours.speed) },
                  pushColour: { value: new THREE.Vector3().fromArray(limitColours.acceleration) } },
      depthTest: false,
      depthWrite: false,
      vertexShader: [
        'attribute float radius;', 'attribute float kind;', 'uniform float viewportHeight;',
        'uniform float minimum;', 'varying float vSpeed;', 'varying float vPush;',
        'varying float vHalf;',
        'void main() {',
        '  vec4 mv = modelViewMatrix * vec4(position, 1.0);',
        '  gl_Position = projectionMatrix * mv;',
        '  float size = 1.5 * radius * projectionMatrix[1][1] * viewportHeight / max(-mv.z, 1e-6);',
        '  gl_PointSize = kind > 0.5 ? max(size, minimum) : 0.0;',
        // Decided here, from the exact attribute: a varying may reach the fragments a little off.
        '  vSpeed = kind > 0.5 && kind < 1.5 || kind > 2.5 ? 1.0 : 0.0;',
        '  vPush = kind > 1.5 ? 1.0 : 0.0;',
        '  vHalf = 0.5 * gl_PointSize;',
        '}'].join('\n'),
      fragmentShader: [
        'uniform vec3 speedColour;', 'uniform vec3 pushColour;',
        'varying float vSpeed;', 'varying float vPush;', 'varying float vHalf;',
        'void main() {',
        '  float px = length(gl_PointCoord * 2.0 - 1.0) * vHalf, w = max(2.0, 0.12 * vHalf);',
        '  float band = (vHalf - px) / w;',
        '  bool speed = vSpeed > 0.5, push = vPush > 0.5;',
        '  if (band >= 0.0 && band < 1.0 && (speed || push))',
        '    gl_FragColor = vec4(speed ? speedColour : pushColour, 1.0);',
        '  else if (band >= 1.25 && band < 2.25 && speed && push)',
        '    gl_FragColor = vec4(pushColour, 1.0);',
        '  else discard;',
        '}'].join('\n')
    }));
    limitMarks.frustumCulled = false;
    limitMarks.renderOrder = 1;
    scene.add(limitMarks);
  }
  // 1: object i at its top speed, 2: at its acceleration limit, 3: both; 0: neither or none.
  function limitsOf(i) {
    if (!limited) return 0;
    var top = M.maxSpeed[i], push = M.maxAcceleration[i];
    return (top !== null && speed[i] >= (1 - kNear) * top ? 1 : 0) +
           (push !== null && control[i] >= (1 - kNear) * push ? 2 : 0);
  }

  // The instanced spheres where the objects are now (a crowd's: when one is to be picked).
  function placeSpheres() {
    var m = objects.instanceMatrix.array;
    for (var i = 0; i < n; ++i) {
      var r = M.radii[i], o = 16 * i;
      m[o] = r; m[o + 5] = r; m[o + 10] = r; m[o + 15] = 1;
      m[o + 12] = x[3 * i]; m[o + 13] = x[3 * i + 1]; m[o + 14] = x[3 * i + 2];
    }
    objects.instanceMatrix.needsUpdate = true;
  }

  // Each object's path so far: whole for a few objects; for a crowd, a short tail fading into
  // the background, in render's 4,000 segments among them all (at least one each; none above
  // 5,000 objects, whose tails would cost SwiftShader more than their discs).
  var paths = [], tails = null;
  var tailSegments = few || n > 5000 ? 0 : Math.min(8, Math.max(1, Math.floor(4000 / n)));
  if (few) {
    for (i = 0; i < n; ++i) {
      var pts = new Float32Array(3 * S);
      for (var k = 0; k < S; ++k) {
        var f = sample(k);
        for (a = 0; a < 3; ++a) pts[3 * k + a] = coord(f, i, a);
      }
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
      var line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colours[i] }));
      line.frustumCulled = false;
      paths.push(line);
      scene.add(line);
    }
  } else if (tailSegments >= 1) {
    var tg = new THREE.BufferGeometry();
    tg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * n * tailSegments), 3));
    tg.setAttribute('color', new THREE.BufferAttribute(new Float32Array(6 * n * tailSegments), 3));
    tails = new THREE.LineSegments(tg, new THREE.LineBasicMaterial({
      vertexColors: THREE.VertexColors }));
    tails.frustumCulled = false;
    scene.add(tails);
  }

  // Bullet's contacts, each a red sphere where it touched, shown while it lasted (to within the
  // samples' spacing, so that a contact between two samples is not skipped).
  var minRadius = M.radii.reduce(function (a, b) { return Math.min(a, b); }, Infinity);
  var contactMarks = M.contacts.map(function (c) {
    var m = ball(c.where, 0.5 * minRadius, new THREE.Color(0.9, 0.05, 0.05), 1);
    m.visible = false;
    return m;
  });
  var spacing = S > 1 ? (times[S - 1] - times[0]) / (S - 1) : 0;
  function contactsNow() {
    var now = [];
    M.contacts.forEach(function (c, k) {
      var on = c.tStart - spacing / 2 <= state.t && state.t <= c.tEnd + spacing / 2;
      contactMarks[k].visible = on;
      if (on) now.push(c.a + '\u2013' + c.b);
    });
    return now;
  }

  // The closest pair so far, joined by a red line; the picked object, ringed.
  var closestLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(
    [new THREE.Vector3(), new THREE.Vector3()]), new THREE.LineBasicMaterial({ color: 0xd62728 }));
  closestLine.frustumCulled = false;
  scene.add(closestLine);
  var ring = new THREE.Mesh(unitSphere, new THREE.MeshBasicMaterial({
    color: 0xd62728, wireframe: true }));
  ring.visible = false;
  scene.add(ring);

  // The state: the time shown, the positions there (between the samples around it, as render
  // interpolates), the speed of play and the object picked.
  var state = { t: times[0], playing: false, loop: false, speed: 1, selected: -1, frames: 0,
                firstFrameMs: null, dirty: true };
  var x = new Float64Array(3 * n), speed = new Float64Array(n), control = new Float64Array(n);
  function progressColour(p, out) {
    var c = M.progressColours, at = Math.min(Math.max(p, 0), 1) * (c.length - 1);
    var k = Math.min(c.length - 2, Math.floor(at)), f = at - k;
    out.setRGB((1 - f) * c[k][0] + f * c[k + 1][0], (1 - f) * c[k][1] + f * c[k + 1][1],
               (1 - f) * c[k][2] + f * c[k + 1][2]);
  }
  function progress(i) {
    var dx = x[3 * i] - M.targets[3 * i], dy = x[3 * i + 1] - M.targets[3 * i + 1],
        dz = x[3 * i + 2] - M.targets[3 * i + 2], r = M.targetRadii[i];
    var d = Math.sqrt(dx * dx + dy * dy + dz * dz);
    if (d <= r) return 1;
    var ex = start[3 * i] - M.targets[3 * i], ey = start[3 * i + 1] - M.targets[3 * i + 1],
        ez = start[3 * i + 2] - M.targets[3 * i + 2];
    var d0 = Math.sqrt(ex * ex + ey * ey + ez * ez);
    return d0 <= r ? 0 : Math.min(Math.max((d0 - d) / (d0 - r), 0), 1);
  }
  function place() {
    var k = sampleBefore(state.t), f0 = sample(k), k1 = Math.min(k + 1, S - 1), f1 = sample(k1);
    var w = k1 > k ? (state.t - times[k]) / (times[k1] - times[k]) : 0;
    w = Math.min(Math.max(w, 0), 1);
    var c = colourArray, col = new THREE.Color();
    for (var i = 0; i < n; ++i) {
      for (var a = 0; a < 3; ++a)
        x[3 * i + a] = (1 - w) * coord(f0, i, a) + w * coord(f1, i, a);
      speed[i] = ((1 - w) * f0[3 * n + i] + w * f1[3 * n + i]) * M.speedStep;
      control[i] = ((1 - w) * f0[4 * n + i] + w * f1[4 * n + i]) * M.controlStep;
      if (few) col.copy(colours[i]); else progressColour(progress(i), col);
      colours[i].copy(col);
      c[3 * i] = col.r; c[3 * i + 1] = col.g; c[3 * i + 2] = col.b;
    }
    if (few) placeSpheres();
    else {
      dots.geometry.attributes.position.array.set(x);
      dots.geometry.attributes.position.needsUpdate = true;
      dotColour.needsUpdate = true;
    }
    instanceColour.needsUpdate = true;
    if (limitMarks) placeLimits();
    paths.forEach(function (p) { p.geometry.setDrawRange(0, k + 1); });
    if (tails) placeTails();
    var pair = M.closest[k], cp = closestLine.geometry.attributes.position.array;
    closestLine.visible = !!pair;
    if (pair) {
      for (a = 0; a < 3; ++a) { cp[a] = x[3 * pair[0] + a]; cp[3 + a] = x[3 * pair[1] + a]; }
      closestLine.geometry.attributes.position.needsUpdate = true;
    }
    if (state.selected >= 0) {
      var s = state.selected;
      ring.position.set(x[3 * s], x[3 * s + 1], x[3 * s + 2]);
      ring.scale.setScalar(1.25 * M.radii[s]);
    }
    return k;
  }
  // The rings of the objects at a limit now, and how many there are of each kind.
  var atLimit = { speed: 0, acceleration: 0 };
  function placeLimits() {
    atLimit.speed = 0;
    atLimit.acceleration = 0;
    for (var i = 0; i < n; ++i) {
      var kind = limitsOf(i);
      limitKind[i] = kind;
      atLimit.speed += kind & 1;
      atLimit.acceleration += kind >> 1;
    }
    limitMarks.geometry.attributes.position.array.set(x);
    limitMarks.geometry.attributes.position.needsUpdate = true;
    limitMarks.geometry.attributes.kind.needsUpdate = true;
  }
  // A crowd's tails, as render draws them: each object's way over the last 1/25 of the run, in
  // tailSegments segments at equal times, fading into the background behind it.
  var tailPoints = [];
  function positionsAt(t, out) {
    var k = sampleBefore(t), f0 = sample(k), k1 = Math.min(k + 1, S - 1), f1 = sample(k1);
    var w = k1 > k ? Math.min(Math.max((t - times[k]) / (times[k1] - times[k]), 0), 1) : 0;
    for (var i = 0; i < n; ++i) {
      for (var a = 0; a < 3; ++a) out[3 * i + a] = (1 - w) * coord(f0, i, a) + w * coord(f1, i, a);
    }
  }
  function placeTails() {
    var p = tails.geometry.attributes.position.array, c = tails.geometry.attributes.color.array;
    var from = Math.max(t0, state.t - M.duration / 25);
    for (var s = 0; s < tailSegments; ++s) {
      if (!tailPoints[s]) tailPoints[s] = new Float32Array(3 * n);
      positionsAt(from + (state.t - from) * s / tailSegments, tailPoints[s]);
    }
    tailPoints[tailSegments] = x;
    for (var i = 0; i < n; ++i) {
      for (s = 0; s < tailSegments; ++s) {
        var o = 6 * (i * tailSegments + s);
        for (var e = 0; e < 2; ++e) {
          var from3 = tailPoints[s + e], fade = 0.8 * (s + e) / tailSegments;
          p[o + 3 * e] = from3[3 * i];
          p[o + 3 * e + 1] = from3[3 * i + 1];
          p[o + 3 * e + 2] = from3[3 * i + 2];
          c[o + 3 * e] = 1 - fade * (1 - colours[i].r);
          c[o + 3 * e + 1] = 1 - fade * (1 - colours[i].g);
          c[o + 3 * e + 2] = 1 - fade * (1 - colours[i].b);
        }
      }
    }
    tails.geometry.attributes.position.needsUpdate = true;
    tails.geometry.attributes.color.needsUpdate = true;
  }

  // The controls: orbit, pan and zoom; play, the time, the speed, the cameras.
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.addEventListener('change', function () { state.dirty = true; });
  var bar = document.createElement('div');
  bar.className = 'replay-bar';
  bar.innerHTML =
    '<button id="replay-play">play</button> ' +
    '<input id="replay-time" type="range" min="0" max="1000" step="1" value="0" style="width:40%"> ' +
    '<span id="replay-clock"></span> speed <select id="replay-speed"></select> camera ' +
    '<span id="replay-cameras"></span>';
  root.appendChild(bar);
  root.appendChild(canvas);
  var info = document.createElement('div');
  info.id = 'replay-pick';
  info.textContent = 'Click an object to see its name, position and speed.';
  root.appendChild(info);
  var closestInfo = document.createElement('div');
  closestInfo.id = 'replay-closest';
  root.appendChild(closestInfo);
  var limitsInfo = document.createElement('div');
  limitsInfo.id = 'replay-limits';
  root.appendChild(limitsInfo);
  var table = document.createElement('table');
  table.id = 'replay-table';
  table.innerHTML = '<tr><th>object</th><th>position</th><th>speed</th><th>|u|</th>' +
                    '<th>distance to target</th><th>nearest neighbour (surface to surface)</th>' +
                    '<th>time to target</th>' + (limited ? '<th>at a limit</th>' : '') + '</tr>';
  var columns = limited ? 7 : 6;
  root.appendChild(table);

  var playButton = bar.querySelector('#replay-play'), slider = bar.querySelector('#replay-time');
  var clock = bar.querySelector('#replay-clock'), speedSelect = bar.querySelector('#replay-speed');
  [0.25, 0.5, 1, 2, 4, 8, 16].forEach(function (v) {
    var o = document.createElement('option');
    o.value = v; o.textContent = 'x' + v; o.selected = v === 1;
    speedSelect.appendChild(o);
  });
  var t0 = times[0], t1 = times[S - 1];
  function setTime(t) {
    state.t = Math.min(Math.max(t, t0), t1);
    slider.value = t1 > t0 ? Math.round(1000 * (state.t - t0) / (t1 - t0)) : 0;
    state.dirty = true;
    state.placed = false;
  }
  slider.addEventListener('input', function () {
    setTime(t0 + (t1 - t0) * slider.value / 1000);
  });
  speedSelect.addEventListener('change', function () { state.speed = +speedSelect.value; });
  function play() {
    if (state.t >= t1) setTime(t0);
    state.playing = true;
    playButton.textContent = 'pause';
    last = null;
  }
  function pause() {
    state.playing = false;
    playButton.textContent = 'play';
  }
  playButton.addEventListener('click', function () { if (state.playing) pause(); else play(); });

  // The cameras: render's presets, and the poster's own matrices where render drew one.
  var presets = {};
  M.cameras.forEach(function (c) { presets[c.name] = c; });
  var posterMatrix = null;
  if (M.poster) {
    presets.poster = M.poster.camera;
    posterMatrix = new THREE.Matrix4().fromArray(M.poster.viewProjection);
  }
  function usePreset(name) {
    var c = presets[name];
    if (!c) throw new Error('no camera "' + name + '"');
    camera.up.set(c.up[0], c.up[1], c.up[2]);
    camera.position.set(c.eye[0], c.eye[1], c.eye[2]);
    controls.target.set(c.target[0], c.target[1], c.target[2]);
    camera.fov = c.fov;
    var dist = camera.position.distanceTo(controls.target);
    camera.near = Math.max(1e-3, 0.01 * dist);
    camera.far = 50 * dist;
    camera.lookAt(controls.target);
    camera.updateProjectionMatrix();
    controls.update();
    camera.updateMatrixWorld(true);
    if (name === 'poster') {
      // render's world-to-clip matrix, less three's view of the same camera: render's projection.
      camera.projectionMatrix.copy(posterMatrix).multiply(camera.matrixWorld);
      camera.projectionMatrixInverse.getInverse(camera.projectionMatrix);
      setTime(M.poster.t);
    }
    state.preset = name;
    state.dirty = true;
  }
  // Back to how the page opened: the poster's camera and time where render drew one, else the
  // first preset at the start.
  function reset() {
    pause();
    usePreset(M.poster ? 'poster' : Object.keys(presets)[0]);
    setTime(M.poster ? M.poster.t : t0);
  }
  var cameraBar = bar.querySelector('#replay-cameras');
  Object.keys(presets).concat(['reset']).forEach(function (name) {
    var b = document.createElement('button');
    b.textContent = name;
    b.addEventListener('click', function () {
      if (name === 'reset') reset(); else usePreset(name);
    });
    cameraBar.appendChild(b);
    cameraBar.appendChild(document.createTextNode(' '));
  });

  // Picking: a click (not a drag) on an object's sphere; a click on a table row.
  function fmt(v, d) { return (+v).toFixed(d === undefined ? 3 : d); }
  function nearest(i) {
    var best = -1, bestD = Infinity;
    for (var j = 0; j < n; ++j) {
      if (j === i) continue;
      var dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
      var d = Math.sqrt(dx * dx + dy * dy + dz * dz) - M.radii[i] - M.radii[j];
      if (d < bestD) { bestD = d; best = j; }
    }
    return { index: best, distance: bestD };
  }
  function describe(i) {
    var dx = x[3 * i] - M.targets[3 * i], dy = x[3 * i + 1] - M.targets[3 * i + 1],
        dz = x[3 * i + 2] - M.targets[3 * i + 2], nb = nearest(i);
    var home = M.timeToTarget[i], kind = limitsOf(i);
    return { index: i, name: M.names[i], position: [x[3 * i], x[3 * i + 1], x[3 * i + 2]],
             speed: speed[i], control: control[i],
             distanceToTarget: Math.sqrt(dx * dx + dy * dy + dz * dz),
             timeToTarget: home === undefined ? null : home,
             nearest: nb.index >= 0 ? M.names[nb.index] : null, nearestDistance: nb.distance,
             maxSpeed: limited ? M.maxSpeed[i] : null,
             maxAcceleration: limited ? M.maxAcceleration[i] : null,
             atTopSpeed: (kind & 1) === 1, atAccelerationLimit: kind >= 2 };
  }
  // What a pick says of the limits: '' for an object at neither.
  function limitWords(d) {
    var said = [];
    if (d.atTopSpeed) said.push('at its top speed (max_speed ' + fmt(d.maxSpeed, 3) + ')');
    if (d.atAccelerationLimit)
      said.push('at its acceleration limit (max_acceleration ' + fmt(d.maxAcceleration, 3) + ')');
    return said.join(' and ');
  }
  var rows = new Map();
  function showPick() {
    rows.forEach(function (tr, i) {
      var d = describe(i);
      tr.cells[1].textContent = d.position.map(function (v) { return fmt(v, 2); }).join(', ');
      tr.cells[2].textContent = fmt(d.speed);
      tr.cells[3].textContent = fmt(d.control);
      tr.cells[4].textContent = fmt(d.distanceToTarget);
      tr.cells[5].textContent = d.nearest === null ? 'none' : d.nearest + ', ' + fmt(d.nearestDistance);
      tr.cells[6].textContent = d.timeToTarget === null ? 'never' : fmt(d.timeToTarget, 2) + ' s';
      if (limited) tr.cells[7].textContent = limitWords(d).replace(/ \(.*?\)/g, '') || 'no';
      tr.className = i === state.selected ? 'replay-selected' : '';
    });
    if (state.selected < 0) return;
    var d = describe(state.selected);
    info.textContent = d.name + ' at t = ' + fmt(state.t, 2) + ' s: position (' +
      d.position.map(function (v) { return fmt(v, 3); }).join(', ') + '), speed ' + fmt(d.speed) +
      ', |u| ' + fmt(d.control) + (limitWords(d) ? ' (' + limitWords(d) + ')' : '') +
      ', distance to target ' + fmt(d.distanceToTarget) + ', nearest ' +
      (d.nearest === null ? 'none' : d.nearest + ' (' + fmt(d.nearestDistance) + ' apart)') +
      (d.timeToTarget === null ? '; never arrived for good'
                               : '; in its target for good from t = ' + fmt(d.timeToTarget, 2) + ' s');
  }
  function select(i) {
    state.selected = i;
    ring.visible = i >= 0;
    if (i >= 0 && !rows.has(i)) {
      var tr = table.insertRow(-1);
      tr.dataset.index = i;
      tr.insertCell(-1).textContent = M.names[i];
      for (var c = 0; c < columns; ++c) tr.insertCell(-1);
      tr.addEventListener('click', function () { select(+tr.dataset.index); });
      rows.set(i, tr);
    }
    state.dirty = true;
    state.placed = false;
  }
  if (few) for (var r = 0; r < n; ++r) { select(r); }
  select(-1);
  var raycaster = new THREE.Raycaster(), down = null;
  canvas.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var rect = canvas.getBoundingClientRect();
    var ndc = new THREE.Vector2(
      (e.clientX - rect.left - canvas.clientLeft) / canvas.clientWidth * 2 - 1,
      1 - (e.clientY - rect.top - canvas.clientTop) / canvas.clientHeight * 2);
    if (!few) placeSpheres();
    objects.updateMatrixWorld();
    raycaster.setFromCamera(ndc, camera);
    var hits = raycaster.intersectObject(objects);
    if (hits.length) select(hits[0].instanceId);
  });

  // The limits the objects share, or 'per object'.
  function limitText() {
    function shared(l, name) {
      var set = l.filter(function (v) { return v !== null; });
      if (!set.length) return 'no ' + name;
      var same = set.length === l.length && set.every(function (v) { return v === set[0]; });
      return name + ' ' + (same ? fmt(set[0], 3) : 'per object');
    }
    return shared(M.maxSpeed, 'max_speed') + ', ' + shared(M.maxAcceleration, 'max_acceleration');
  }

  function placed() {
    if (state.placed) return state.k;
    state.k = place();
    state.placed = true;
    return state.k;
  }

  // The drawing: at every animation frame while playing, else when something changed.
  var last = null;
  var started = performance.now();
  function draw(now) {
    requestAnimationFrame(draw);
    if (state.playing) {
      if (last !== null) {
        var t = state.t + (now - last) / 1000 * state.speed;
        if (t >= t1 && state.loop) t = t0 + (t - t1) % Math.max(t1 - t0, 1e-9);
        else if (t >= t1) { t = t1; pause(); }
        setTime(t);
      }
      last = now;
    }
    if (!state.dirty) return;
    var k = placed();
    clock.textContent = 't = ' + fmt(state.t, 2) + ' s';
    var pair = M.closest[k];
    closestInfo.textContent = pair
      ? 'closest pair so far (red line; surface to surface, over the samples shown): ' +
        M.names[pair[0]] + '\u2013' + M.names[pair[1]] + ', ' + fmt(pair[2])
      : 'closest pair so far: ' + (M.closestNote || 'none');
    var touching = contactsNow();
    state.contactsShown = touching.length;
    if (M.contactCount > 0) {
      closestInfo.textContent += '; Bullet reported ' + M.contactCount + ' contact' +
        (M.contactCount > 1 ? 's' : '') + (M.contactCount > M.contacts.length ? ' (the first ' +
        M.contacts.length + ' marked)' : '') + (touching.length ? ', now: ' + touching.join(', ') : '');
    }
    if (limited) {
      limitsInfo.textContent = 'limits (report.json\'s per object): ' + limitText() +
        '; a black ring: at its top speed (within 1% of max_speed), a magenta ring: at its ' +
        'acceleration limit (|u| within 1% of max_acceleration); now ' + atLimit.speed +
        ' at top speed, ' + atLimit.acceleration + ' at the acceleration limit';
    }
    showPick();
    renderer.render(scene, camera);
    state.frames += 1;
    if (state.firstFrameMs === null) state.firstFrameMs = performance.now();
    state.dirty = state.playing;
  }
  reset();
  requestAnimationFrame(draw);

  // For the tests and the benchmark.
  window.findpathReplay = {
    objects: n,
    samples: S,
    times: times,
    quantum: Math.max(M.step[0], M.step[1], M.step[2]),
    names: M.names,
    cameras: Object.keys(presets),
    get frames() { return state.frames; },
    get time() { return state.t; },
    get selected() { return state.selected >= 0 ? M.names[state.selected] : null; },
    get preset() { return state.preset; },
    get playing() { return state.playing; },
    // Bullet's contacts marked at the time shown.
    get contactsShown() { return state.contactsShown; },
    // The objects ringed at a limit at the time shown: {speed: [i...], acceleration: [i...]}.
    atLimits: function () {
      placed();
      var out = { speed: [], acceleration: [] };
      for (var i = 0; limited && i < n; ++i) {
        if (limitKind[i] === 1 || limitKind[i] === 3) out.speed.push(i);
        if (limitKind[i] >= 2) out.acceleration.push(i);
      }
      return out;
    },
    limitColours: limitColours,
    // The half width of object i's limit ring on the page, in client pixels.
    ringRadius: function (i) {
      placed();
      var v = new THREE.Vector3(x[3 * i], x[3 * i + 1], x[3 * i + 2])
        .applyMatrix4(camera.matrixWorldInverse);
      var size = 1.5 * M.radii[i] * camera.projectionMatrix.elements[5] * height /
                 Math.max(-v.z, 1e-6);
      return 0.5 * Math.max(size, 16);
    },
    contacts: M.contacts,
    // Milliseconds from the navigation's start to the first frame drawn.
    get firstFrame() { return state.firstFrameMs; },
    setTime: function (t) { pause(); setTime(t); },
    play: function (loop) { state.loop = !!loop; play(); },
    pause: pause,
    usePreset: usePreset,
    reset: reset,
    select: select,
    describe: function (i) { placed(); return describe(i); },
    // Positions shown now (x, y, z of each object), and those of sample k as the page holds it.
    positions: function () { placed(); return Array.from(x); },
    samplePositions: function (k) {
      var f = sample(k), out = new Array(3 * n);
      for (var i = 0; i < 3 * n; ++i) out[i] = coord(f, Math.floor(i / 3), i % 3);
      return out;
    },
    // Where object i's centre is on the page now: client pixels, as a mouse event has them.
    project: function (i) {
      placed();
      var v = new THREE.Vector3(x[3 * i], x[3 * i + 1], x[3 * i + 2]).project(camera);
      // Inside the canvas's border: its drawing is clientWidth x clientHeight pixels.
      var rect = canvas.getBoundingClientRect();
      var cx = (v.x + 1) / 2 * canvas.clientWidth, cy = (1 - v.y) / 2 * canvas.clientHeight;
      return { x: rect.left + canvas.clientLeft + cx, y: rect.top + canvas.clientTop + cy,
               canvasX: cx, canvasY: cy };
    },
    startedAt: started
  };
})();
