// The viewer of `voxnav view` (apps/voxnav/view/voxnav-view.js): three.js r111 (Debian's
// libjs-three), classic scripts so that the page works from file:// with no server.
//
// window.VOXNAV_DATA (scene-data.js) holds the .glb as base64 and, for a navigation result, the
// navigable space with its distances; routes are found here by the same descent as voxnav's
// planRoute (navigation/routes.h): from the reachable space voxel nearest to the start, step to
// the neighbour (the field's own moves, in their order) with the smallest distance until 0.
//
// window.voxnav is the page's interface for tests and users: state ('loading', 'ready',
// 'error'), firstFrameMs (ms after navigation start; its steps in timings), frames, legend,
// setCut(h), routeFrom(x, y, z), lastPick.
(function () {
  'use strict';
  var api = { state: 'loading', error: '', firstFrameMs: null, frames: 0, legend: [], lastPick: null,
              timings: { scriptMs: performance.now() } };
  window.voxnav = api;

  function fail(message) {
    api.state = 'error';
    api.error = String(message);
    document.getElementById('error').textContent = 'voxnav view: ' + api.error;
    console.error('voxnav view: ' + api.error);
  }

  function decodeBase64(text) {
    var bin = atob(text), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes.buffer;
  }

  // voxnav's world (z up) <-> glTF/three.js (y up): (x, y, z) -> (x, z, -y).
  function toThree(p) { return new THREE.Vector3(p[0], p[2], -p[1]); }
  function toWorld(v) { return [v.x, -v.z, v.y]; }

  var data = window.VOXNAV_DATA;
  if (!data || !data.glb) { fail('scene-data.js is missing or holds no scene'); return; }
  document.getElementById('title').textContent = data.title || 'voxnav';

  var canvas = document.getElementById('view');
  // The drawing buffer at the window's size from the start, not resized at the first frame.
  canvas.width = Math.floor(canvas.clientWidth * (window.devicePixelRatio || 1));
  canvas.height = Math.floor(canvas.clientHeight * (window.devicePixelRatio || 1));
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.gammaOutput = true;  // r111: colours are linear in the scene, sRGB on the screen
  renderer.gammaFactor = 2.2;
  api.timings.rendererMs = performance.now();  // a WebGL context: waits for the browser's GPU process
  var scene3 = new THREE.Scene();
  scene3.background = new THREE.Color(0xf4f4f2);
  scene3.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 0.85));
  var sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(0.4, 1.0, 0.6);
  scene3.add(sun);
  var camera = new THREE.PerspectiveCamera(40, 1, 0.05, 2000);
  var controls = new THREE.OrbitControls(camera, canvas);
  var cutPlane = new THREE.Plane(new THREE.Vector3(0, -1, 0), 1e9);
  renderer.clippingPlanes = [cutPlane];
  var pendingFrame = false, frameWaiters = [];
  var layers = {};          // layer name -> [objects]
  var routeObject = null;

  function draw() {
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene3, camera);
    api.frames += 1;
    var waiters = frameWaiters;
    frameWaiters = [];
    waiters.forEach(function (f) { f(); });
  }
  function requestDraw() {
    if (pendingFrame) return;
    pendingFrame = true;
    requestAnimationFrame(function () { pendingFrame = false; draw(); });
  }
  function nextFrame() {
    return new Promise(function (resolve) { frameWaiters.push(resolve); requestDraw(); });
  }
  controls.addEventListener('change', requestDraw);
  window.addEventListener('resize', requestDraw);

  // --- navigation data: the navigable space as column runs, distances, floor bits (deflated) -----
  // Layout (view_page.cpp): runs x uint32 column (x + nx y), runs x uint16 z0, runs x uint16
  // length, voxels x distance (u16/u32 in distance_unit_m, all ones = unreached; or f32 metres),
  // ceil(voxels / 8) floor bits; each array starts 4-aligned.
  var nav = null;
  function inflate(bytes) {
    if (typeof DecompressionStream === 'undefined') return Promise.reject(new Error('this browser has no DecompressionStream'));
    var stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Response(stream).arrayBuffer();
  }
  function prepareNav() {
    if (!data.nav) return Promise.resolve();
    return inflate(decodeBase64(data.nav.space)).then(function (buf) {
      var n = data.nav, R = n.runs, N = n.voxels, at = 0;
      function take(Type, count) {
        var a = new Type(buf, at, count);
        at += count * Type.BYTES_PER_ELEMENT;
        at = (at + 3) & ~3;
        return a;
      }
      if (buf.byteLength !== n.bytes) throw new Error('the navigation data is ' + buf.byteLength + ' bytes, not ' + n.bytes);
      n.runColumn = take(Uint32Array, R);
      n.runZ0 = take(Uint16Array, R);
      n.runLength = take(Uint16Array, R);
      n.dist = take(n.distance_encoding === 'u16' ? Uint16Array : n.distance_encoding === 'u32' ? Uint32Array : Float32Array, N);
      n.floorBits = take(Uint8Array, (N + 7) >> 3);
      n.unreached = n.distance_encoding === 'u16' ? 65535 : n.distance_encoding === 'u32' ? 4294967295 : Infinity;
      n.runFirst = new Uint32Array(R);
      n.columnRun = new Int32Array(n.dims[0] * n.dims[1]).fill(-1);
      for (var r = 0, first = 0; r < R; ++r) {
        n.runFirst[r] = first;
        first += n.runLength[r];
        if (n.columnRun[n.runColumn[r]] < 0) n.columnRun[n.runColumn[r]] = r;
      }
      nav = n;
    });
  }
  function findVoxel(x, y, z) {
    var d = nav.dims;
    if (x < 0 || y < 0 || z < 0 || x >= d[0] || y >= d[1] || z >= d[2]) return -1;
    var column = x + d[0] * y;
    for (var r = nav.columnRun[column]; r >= 0 && r < nav.runs && nav.runColumn[r] === column; ++r) {
      if (z >= nav.runZ0[r] && z < nav.runZ0[r] + nav.runLength[r]) return nav.runFirst[r] + z - nav.runZ0[r];
    }
    return -1;
  }
  function reached(i) { return nav.dist[i] !== nav.unreached && isFinite(nav.dist[i]); }
  function isFloor(i) { return (nav.floorBits[i >> 3] >> (i & 7)) & 1; }
  function metres(i) { return nav.dist[i] * nav.distance_unit_m; }
  function centre(v) {
    var s = nav.voxel, o = nav.origin;
    return [o[0] + (v[0] + 0.5) * s, o[1] + (v[1] + 0.5) * s, o[2] + (v[2] + 0.5) * s];
  }
  // The top of the navigable floor voxel of v's column at or below v (routes.cpp standingPoint).
  function standingPoint(v) {
    var z = v[2];
    while (z >= 0) {
      var i = findVoxel(v[0], v[1], z);
      if (i < 0 || isFloor(i)) break;
      --z;
    }
    var c = centre([v[0], v[1], z]);
    return [c[0], c[1], c[2] + 0.5 * nav.voxel];
  }
  function routeFrom(x, y, z) {
    if (!nav) return { reached: false, why: 'this view holds no navigation result' };
    var s = nav.voxel, o = nav.origin, tol = nav.snap_m;
    var c = [Math.floor((x - o[0]) / s), Math.floor((y - o[1]) / s), Math.floor((z - o[2]) / s)];
    var reach = Math.ceil(tol / s) + 1, best = Infinity, start = -1, sv = null;
    for (var yy = c[1] - reach; yy <= c[1] + reach; ++yy) {
      for (var xx = c[0] - reach; xx <= c[0] + reach; ++xx) {
        for (var zz = c[2] - reach; zz <= c[2] + reach; ++zz) {
          var i = findVoxel(xx, yy, zz);
          if (i < 0 || !reached(i)) continue;
          var p = centre([xx, yy, zz]);
          var dd = Math.sqrt((p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z));
          if (dd < best) { best = dd; start = i; sv = [xx, yy, zz]; }
        }
      }
    }
    if (start < 0 || best > tol + 0.5 * Math.sqrt(3) * s) {
      return { reached: false, why: 'no navigable voxel connected to an exit within ' + tol + ' m' };
    }
    var i0 = start, v = sv, voxels = [v.slice()], distance = metres(start), guard = nav.voxels + 1;
    while (nav.dist[i0] > 0 && guard-- > 0) {
      var next = -1, nextV = null;
      for (var m = 0; m < nav.moves.length; ++m) {
        var mv = nav.moves[m], w = [v[0] + mv[0], v[1] + mv[1], v[2] + mv[2]];
        var j = findVoxel(w[0], w[1], w[2]);
        if (j < 0) continue;
        var ok = true, crossed = mv[3] || [];
        for (var k = 0; k < crossed.length && ok; ++k) ok = findVoxel(v[0] + crossed[k][0], v[1] + crossed[k][1], v[2] + crossed[k][2]) >= 0;
        if (!ok) continue;
        if (next < 0 ? nav.dist[j] < nav.dist[i0] : nav.dist[j] < nav.dist[next]) { next = j; nextV = w; }
      }
      if (next < 0) return { reached: false, why: 'the descent found no lower neighbour (not a distance field?)' };
      i0 = next;
      v = nextV;
      voxels.push(v.slice());
    }
    var points = [], length = 0;
    voxels.forEach(function (vox) {
      var p = standingPoint(vox), last = points[points.length - 1];
      if (last) {
        var dl = Math.sqrt((p[0] - last[0]) * (p[0] - last[0]) + (p[1] - last[1]) * (p[1] - last[1]) + (p[2] - last[2]) * (p[2] - last[2]));
        if (dl <= 1e-9) return;
        length += dl;
      }
      points.push(p);
    });
    return { reached: true, distance_m: distance, length_m: length, exit: exitName(voxels[voxels.length - 1]), start_voxel: sv,
             points: points };
  }
  function exitName(v) {
    for (var e = 0; e < nav.exit_voxels.length; ++e) {
      var x = nav.exit_voxels[e];
      if (x[0] === v[0] && x[1] === v[1] && x[2] === v[2]) return nav.exits[e];
    }
    return '';
  }

  function showRoute(r) {
    if (routeObject) { scene3.remove(routeObject); routeObject.geometry.dispose(); routeObject = null; }
    if (!r.reached || r.points.length < 2) return;
    var half = 0.7 * nav.voxel, pos = [], idx = [];
    for (var i = 0; i + 1 < r.points.length; ++i) {
      var a = toThree(r.points[i]), b = toThree(r.points[i + 1]);
      a.y += 2 * half; b.y += 2 * half;
      var dir = b.clone().sub(a);
      if (dir.length() < 1e-6) continue;
      dir.normalize();
      var side = dir.clone().cross(new THREE.Vector3(0, 1, 0));
      if (side.length() < 1e-3) side.set(1, 0, 0);
      side.normalize().multiplyScalar(half);
      var up = side.clone().cross(dir).normalize().multiplyScalar(half);
      var ring = [side.clone().add(up), side.clone().negate().add(up), side.clone().negate().sub(up), side.clone().sub(up)];
      var base = pos.length / 3;
      ring.forEach(function (c) { var p = a.clone().add(c); pos.push(p.x, p.y, p.z); });
      ring.forEach(function (c) { var p = b.clone().add(c); pos.push(p.x, p.y, p.z); });
      for (var k = 0; k < 4; ++k) {
        var k1 = (k + 1) % 4;
        idx.push(base + k, base + 4 + k, base + 4 + k1, base + k, base + 4 + k1, base + k1);
      }
    }
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setIndex(idx);
    routeObject = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: 0xff00c0, side: THREE.DoubleSide }));
    routeObject.name = 'picked route';
    scene3.add(routeObject);
  }

  function describe(r) {
    var info = document.getElementById('info');
    if (!r.reached) { info.textContent = 'No route from here: ' + r.why + '.'; return; }
    info.textContent = 'Distance to exit ' + r.exit + ': ' + r.distance_m.toFixed(2) + ' m (route drawn: ' +
                       r.length_m.toFixed(2) + ' m of descent).';
  }

  api.routeFrom = function (x, y, z) {
    var r = routeFrom(x, y, z);
    api.lastPick = r;
    describe(r);
    showRoute(r);
    requestDraw();
    return r;
  };

  // --- picking: a click (not a drag) on a visible floor ------------------------------------------
  var down = null;
  canvas.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var rect = canvas.getBoundingClientRect();
    var ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    var ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, camera);
    var targets = (layers['floor'] || []).concat(layers['floor-exits'] || []).filter(function (o) { return o.visible; });
    var hits = ray.intersectObjects(targets, true).filter(function (h) { return cutPlane.distanceToPoint(h.point) >= 0; });
    if (!hits.length) return;
    var p = toWorld(hits[0].point);
    api.routeFrom(p[0], p[1], p[2] - 0.5 * (nav ? nav.voxel : 0));  // the floor voxel under the picked top face
  });

  // --- the cut slider --------------------------------------------------------------------------
  var cut = document.getElementById('cut'), cutValue = document.getElementById('cut-value');
  function applyCut() {
    var h = parseFloat(cut.value);
    cutPlane.constant = h >= parseFloat(cut.max) ? 1e9 : h;
    cutValue.textContent = h >= parseFloat(cut.max) ? 'nothing cut' : 'everything above ' + h.toFixed(2) + ' m hidden';
    requestDraw();
  }
  cut.addEventListener('input', applyCut);
  api.setCut = function (h) {
    cut.value = String(h);
    applyCut();
    return nextFrame();
  };

  function buildLegend(legends) {
    var box = document.getElementById('legend');
    box.innerHTML = '';
    legends.forEach(function (l) {
      var head = document.createElement('div');
      head.textContent = l.quantity + (l.unit ? ' (' + l.unit + ')' : '');
      head.style.fontWeight = 'bold';
      box.appendChild(head);
      l.bands.forEach(function (b) {
        var row = document.createElement('div');
        row.className = 'band';
        var sw = document.createElement('span');
        sw.className = 'swatch';
        sw.style.background = 'rgb(' + b.rgb.join(',') + ')';
        row.appendChild(sw);
        row.appendChild(document.createTextNode(b.label ? b.label : b.from.toFixed(1) + ' - ' + b.to.toFixed(1)));
        box.appendChild(row);
        if (l.layer === 'floor') api.legend.push({ from_m: b.from, to_m: b.to, rgb: b.rgb });
      });
    });
  }

  function buildToggles() {
    var box = document.getElementById('layers');
    var names = { model: 'model', unknown: 'unknown space', floor: 'floor: distance to exit', 'floor-exits': 'floor: nearest exit',
                  routes: 'routes', exits: 'exits', stations: 'stations', scans: 'scans' };
    Object.keys(layers).forEach(function (layer) {
      var label = document.createElement('label'), box1 = document.createElement('input');
      box1.type = 'checkbox';
      box1.id = 'layer-' + layer;
      box1.checked = layer !== 'floor-exits' && layer !== 'scans';  // shown on request: they hide the floor
      layers[layer].forEach(function (o) { o.visible = box1.checked; });
      box1.addEventListener('change', function () {
        layers[layer].forEach(function (o) { o.visible = box1.checked; });
        if (layer === 'floor' && box1.checked && layers['floor-exits']) {
          document.getElementById('layer-floor-exits').checked = false;
          layers['floor-exits'].forEach(function (o) { o.visible = false; });
        }
        if (layer === 'floor-exits' && box1.checked && layers['floor']) {
          document.getElementById('layer-floor').checked = false;
          layers['floor'].forEach(function (o) { o.visible = false; });
        }
        requestDraw();
      });
      label.appendChild(box1);
      label.appendChild(document.createTextNode(' ' + (names[layer] || layer) + ' (' + layers[layer].length + ')'));
      box.appendChild(label);
    });
  }

  prepareNav().then(function () {
    api.timings.navigationMs = performance.now();
    new THREE.GLTFLoader().parse(decodeBase64(data.glb), '', function (gltf) {
      api.timings.sceneMs = performance.now();
      var root = gltf.scene;
      root.traverse(function (o) {
        var layer = o.userData && o.userData.layer;
        if (layer && o !== root) (layers[layer] = layers[layer] || []).push(o);
        if (o.isPoints && o.material) { o.material.size = 2; o.material.sizeAttenuation = false; }
        // Lit surfaces as Phong with flat shading rather than glTF's physically based material: the
        // same look for grey voxel faces, and a far smaller shader to compile (software WebGL
        // compiles the PBR one for a second).
        if (o.isMesh && o.material && o.material.isMeshStandardMaterial) {
          var m = o.material;
          o.material = new THREE.MeshPhongMaterial({ color: m.color, opacity: m.opacity, transparent: m.transparent,
                                                     side: m.side, vertexColors: m.vertexColors, flatShading: true,
                                                     shininess: 0, specular: 0x000000, depthWrite: m.depthWrite });
          m.dispose();
        }
        // The floor lies on the model's top faces: drawn in front of them at equal depth.
        if ((layer === 'floor' || layer === 'floor-exits') && o.material) {
          o.material.polygonOffset = true;
          o.material.polygonOffsetFactor = -2;
          o.material.polygonOffsetUnits = -4;
        }
      });
      scene3.add(root);
      buildLegend((root.userData && root.userData.legends) || []);
      buildToggles();
      var box = new THREE.Box3().setFromObject(root), size = box.getSize(new THREE.Vector3()), mid = box.getCenter(new THREE.Vector3());
      var radius = Math.max(size.x, size.y, size.z);
      controls.target.copy(mid);
      var eye = new THREE.Vector3(0.75, 0.9, 1.0).normalize().multiplyScalar(1.7 * radius);  // from the south-east, above
      camera.position.copy(mid).add(eye);
      camera.near = radius / 200;
      camera.far = radius * 20;
      camera.updateProjectionMatrix();
      controls.update();
      // The slider spans the model's heights (world z = three.js y).
      cut.min = String(box.min.y.toFixed(2));
      cut.max = String(box.max.y.toFixed(2));
      cut.step = String(nav ? nav.voxel : 0.05);
      // The first view cuts above the top storey's floor (the paper's cut-away), when the scene says where.
      var defaultCut = root.userData && root.userData.default_cut_m;
      cut.value = typeof defaultCut === 'number' && defaultCut < box.max.y ? String(defaultCut) : cut.max;
      applyCut();
      nextFrame().then(function () {
        // The frame is drawn when the GPU process has run its commands, not when render() returned
        // (drawCallMs): reading one pixel back waits for that.
        api.timings.drawCallMs = performance.now();
        var gl = renderer.getContext();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        api.firstFrameMs = performance.now();
        api.state = 'ready';
      });
    }, function (e) { fail('the scene could not be read: ' + (e && e.message ? e.message : e)); });
  }).catch(function (e) { fail(e && e.message ? e.message : e); });
})();
