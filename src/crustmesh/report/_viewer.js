/* crustmesh report viewer: a small self-contained WebGL 1 viewer.
 *
 * Reads the JSON block <script type="application/json" id="crustmesh-data">, whose layers hold
 * base64-encoded little-endian Float32 positions and Uint32 indices, and draws them with flat
 * shading (per-face normals), an optional wireframe and point layers. Mouse: drag to orbit,
 * wheel to zoom, shift-drag or right-drag to pan, double-click to reset.
 * No network access, no external code.
 */
(function () {
  "use strict";

  function decodeBase64(text, Type) {
    if (!text) return new Type(0);
    var bin = atob(text);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  // ---- small matrix helpers (column-major 4x4) ----
  function perspective(fovy, aspect, near, far) {
    var f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
  }
  function multiply(a, b) {
    var out = new Array(16);
    for (var c = 0; c < 4; c++) {
      for (var r = 0; r < 4; r++) {
        var s = 0;
        for (var k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        out[c * 4 + r] = s;
      }
    }
    return out;
  }
  function lookAt(eye, center, up) {
    var z = normalize(sub(eye, center));
    var x = normalize(cross(up, z));
    var y = cross(z, x);
    return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function normalize(a) { var n = Math.sqrt(dot(a, a)) || 1; return [a[0] / n, a[1] / n, a[2] / n]; }

  // ---- shaders ----
  var SURFACE_VS = [
    "attribute vec3 aPos;", "attribute vec3 aNormal;", "attribute float aValue;",
    "uniform mat4 uMvp;", "varying vec3 vNormal;", "varying float vValue;",
    "void main() { vNormal = aNormal; vValue = aValue; gl_Position = uMvp * vec4(aPos, 1.0); }"
  ].join("\n");
  var SURFACE_FS = [
    "precision mediump float;",
    "uniform vec3 uFront;", "uniform vec3 uBack;", "uniform vec3 uLight;", "uniform float uAlpha;",
    "uniform float uUseValue;",
    "varying vec3 vNormal;", "varying float vValue;",
    "vec3 ramp(float t) {",
    "  t = clamp(t, 0.0, 1.0);",
    "  return mix(mix(vec3(0.27, 0.0, 0.33), vec3(0.13, 0.57, 0.55), smoothstep(0.0, 0.5, t)),",
    "             vec3(0.99, 0.91, 0.14), smoothstep(0.5, 1.0, t));",
    "}",
    "void main() {",
    "  vec3 n = normalize(vNormal);",
    "  if (!gl_FrontFacing) n = -n;",
    "  float diffuse = max(dot(n, uLight), 0.0);",
    "  vec3 base = gl_FrontFacing ? uFront : uBack;",
    "  if (uUseValue > 0.5) base = ramp(vValue);",
    "  gl_FragColor = vec4(base * (0.28 + 0.72 * diffuse), uAlpha);",
    "}"
  ].join("\n");
  var FLAT_VS = [
    "attribute vec3 aPos;", "uniform mat4 uMvp;", "uniform float uPointSize;",
    "void main() { gl_Position = uMvp * vec4(aPos, 1.0); gl_PointSize = uPointSize; }"
  ].join("\n");
  var FLAT_FS = [
    "precision mediump float;", "uniform vec4 uColor;",
    "void main() { gl_FragColor = uColor; }"
  ].join("\n");

  function compile(gl, type, source) {
    var shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error("shader: " + gl.getShaderInfoLog(shader));
    }
    return shader;
  }
  function program(gl, vs, fs) {
    var p = gl.createProgram();
    gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, vs));
    gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fs));
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error("link: " + gl.getProgramInfoLog(p));
    return p;
  }
  function buffer(gl, data) {
    var b = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, b);
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    return b;
  }

  // Expand indexed triangles into flat-shaded triangle soup with per-face normals.
  function expandTriangles(pos, tri, values) {
    var nf = tri.length / 3;
    var outPos = new Float32Array(nf * 9), outNrm = new Float32Array(nf * 9);
    var outVal = new Float32Array(nf * 3);
    for (var f = 0; f < nf; f++) {
      var a = tri[3 * f] * 3, b = tri[3 * f + 1] * 3, c = tri[3 * f + 2] * 3;
      var ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
      var vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
      var nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      var len = Math.sqrt(nx * nx + ny * ny + nz * nz) || 1;
      nx /= len; ny /= len; nz /= len;
      var corners = [a, b, c];
      for (var k = 0; k < 3; k++) {
        var o = 9 * f + 3 * k, src = corners[k];
        outPos[o] = pos[src]; outPos[o + 1] = pos[src + 1]; outPos[o + 2] = pos[src + 2];
        outNrm[o] = nx; outNrm[o + 1] = ny; outNrm[o + 2] = nz;
        outVal[3 * f + k] = values ? values[src / 3] : 0;
      }
    }
    return { pos: outPos, nrm: outNrm, val: outVal, count: nf * 3 };
  }
  // Segments (pairs of vertex indices) into a flat position list.
  function expandSegments(pos, seg) {
    var out = new Float32Array(seg.length * 3);
    for (var i = 0; i < seg.length; i++) {
      var s = seg[i] * 3;
      out[3 * i] = pos[s]; out[3 * i + 1] = pos[s + 1]; out[3 * i + 2] = pos[s + 2];
    }
    return out;
  }
  function triangleEdges(tri) {
    var seg = new Uint32Array(tri.length * 2);
    for (var f = 0; f < tri.length / 3; f++) {
      var a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
      seg.set([a, b, b, c, c, a], 6 * f);
    }
    return seg;
  }

  function hexColor(hex) {
    var v = parseInt(hex.slice(1), 16);
    return [((v >> 16) & 255) / 255, ((v >> 8) & 255) / 255, (v & 255) / 255];
  }

  function start() {
    var dataNode = document.getElementById("crustmesh-data");
    var canvas = document.getElementById("crustmesh-canvas");
    var status = document.getElementById("crustmesh-status");
    if (!dataNode || !canvas) return;
    var data = JSON.parse(dataNode.textContent);
    var gl = null;
    try {
      gl = canvas.getContext("webgl", { antialias: true, preserveDrawingBuffer: true }) ||
        canvas.getContext("experimental-webgl", { preserveDrawingBuffer: true });
    } catch (e) { gl = null; }
    if (!gl) {
      status.textContent = "WebGL is not available in this browser: the 3D view is disabled; the tables below are complete.";
      document.body.setAttribute("data-viewer", "no-webgl");
      return;
    }
    var surfaceProgram = program(gl, SURFACE_VS, SURFACE_FS);
    var flatProgram = program(gl, FLAT_VS, FLAT_FS);
    var layers = [];

    data.layers.forEach(function (spec) {
      var pos = decodeBase64(spec.positions, Float32Array);
      var layer = { spec: spec, visible: !!spec.visible };
      if (spec.kind === "triangles") {
        var tri = decodeBase64(spec.indices, Uint32Array);
        var values = spec.values ? decodeBase64(spec.values, Float32Array) : null;
        var soup = expandTriangles(pos, tri, values);
        layer.count = soup.count;
        layer.pos = buffer(gl, soup.pos);
        layer.nrm = buffer(gl, soup.nrm);
        layer.val = buffer(gl, soup.val);
        if (spec.wireframe) {
          var lines = expandSegments(pos, triangleEdges(tri));
          layer.wire = buffer(gl, lines);
          layer.wireCount = lines.length / 3;
        }
      } else if (spec.kind === "lines") {
        var segs = decodeBase64(spec.indices, Uint32Array);
        var flat = expandSegments(pos, segs);
        layer.pos = buffer(gl, flat);
        layer.count = flat.length / 3;
      } else {
        layer.pos = buffer(gl, pos);
        layer.count = pos.length / 3;
      }
      layers.push(layer);
    });

    // ---- controls ----
    // "#show=all" or "#show=wireframe,poles p+" in the address turns layers on at start.
    var controls = document.getElementById("crustmesh-controls");
    var state = { wireframe: false };
    var hash = decodeURIComponent((window.location.hash || "").replace(/^#/, ""));
    if (hash.indexOf("show=") === 0) {
      var wanted = hash.slice(5).split(",");
      var all = wanted.indexOf("all") >= 0;
      layers.forEach(function (layer) {
        if (all || wanted.indexOf(layer.spec.label) >= 0) layer.visible = true;
      });
      state.wireframe = all || wanted.indexOf("wireframe") >= 0;
    }
    function addToggle(label, checked, onChange, count) {
      var wrap = document.createElement("label");
      var box = document.createElement("input");
      box.type = "checkbox";
      box.checked = checked;
      box.addEventListener("change", function () { onChange(box.checked); draw(); });
      wrap.appendChild(box);
      wrap.appendChild(document.createTextNode(" " + label + (count !== undefined ? " (" + count + ")" : "")));
      controls.appendChild(wrap);
    }
    layers.forEach(function (layer) {
      addToggle(layer.spec.label, layer.visible, function (on) { layer.visible = on; }, layer.spec.n);
      if (layer.wire) {
        addToggle("wireframe", state.wireframe, function (on) { state.wireframe = on; });
      }
    });

    // ---- camera ----
    var bbox = data.bbox;
    var center = scale(add(bbox[0], bbox[1]), 0.5);
    var radius = 0.5 * Math.sqrt(dot(sub(bbox[1], bbox[0]), sub(bbox[1], bbox[0]))) || 1;
    var cam = {};
    function resetCamera() {
      cam.azimuth = 0.6; cam.elevation = 0.35; cam.distance = 2.6 * radius; cam.target = center.slice();
    }
    resetCamera();

    function eye() {
      var ce = Math.cos(cam.elevation), se = Math.sin(cam.elevation);
      var dir = [ce * Math.sin(cam.azimuth), se, ce * Math.cos(cam.azimuth)];
      return add(cam.target, scale(dir, cam.distance));
    }
    function resize() {
      var dpr = window.devicePixelRatio || 1;
      var w = Math.max(1, Math.floor(canvas.clientWidth * dpr));
      var h = Math.max(1, Math.floor(canvas.clientHeight * dpr));
      if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    }

    function draw() {
      resize();
      gl.viewport(0, 0, canvas.width, canvas.height);
      gl.clearColor(1, 1, 1, 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.enable(gl.DEPTH_TEST);
      var e = eye();
      var view = lookAt(e, cam.target, [0, 1, 0]);
      var near = Math.max(cam.distance - 2 * radius, cam.distance * 0.01, 1e-6);
      // The far plane leaves room for poles well outside the mesh's box.
      var proj = perspective(0.7, canvas.width / canvas.height, near, cam.distance + 20 * radius);
      var mvp = multiply(proj, view);
      // A head light, a little above and to the right of the eye.
      var toEye = normalize(sub(e, cam.target));
      var right = normalize(cross([0, 1, 0], toEye));
      var up = cross(toEye, right);
      var light = normalize(add(add(toEye, scale(up, 0.5)), scale(right, 0.3)));

      // Opaque first, then transparent.
      var ordered = layers.filter(function (l) { return l.visible && !(l.spec.alpha < 1); })
        .concat(layers.filter(function (l) { return l.visible && l.spec.alpha < 1; }));
      ordered.forEach(function (layer) {
        var spec = layer.spec;
        if (spec.kind === "triangles") {
          gl.useProgram(surfaceProgram);
          var alpha = spec.alpha === undefined ? 1 : spec.alpha;
          if (alpha < 1) { gl.enable(gl.BLEND); gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA); gl.depthMask(false); }
          gl.enable(gl.POLYGON_OFFSET_FILL);
          gl.polygonOffset(1, 1);
          gl.uniformMatrix4fv(gl.getUniformLocation(surfaceProgram, "uMvp"), false, new Float32Array(mvp));
          gl.uniform3fv(gl.getUniformLocation(surfaceProgram, "uFront"), hexColor(spec.color));
          gl.uniform3fv(gl.getUniformLocation(surfaceProgram, "uBack"), hexColor(spec.back_color || "#e8913a"));
          gl.uniform3fv(gl.getUniformLocation(surfaceProgram, "uLight"), light);
          gl.uniform1f(gl.getUniformLocation(surfaceProgram, "uAlpha"), alpha);
          gl.uniform1f(gl.getUniformLocation(surfaceProgram, "uUseValue"), spec.values ? 1 : 0);
          bindAttribute(surfaceProgram, "aPos", layer.pos);
          bindAttribute(surfaceProgram, "aNormal", layer.nrm);
          bindAttribute(surfaceProgram, "aValue", layer.val, 1);
          gl.drawArrays(gl.TRIANGLES, 0, layer.count);
          gl.disable(gl.POLYGON_OFFSET_FILL);
          disableAttribute(surfaceProgram, "aNormal");
          disableAttribute(surfaceProgram, "aValue");
          if (alpha < 1) { gl.disable(gl.BLEND); gl.depthMask(true); }
          if (layer.wire && state.wireframe) {
            drawFlat(layer.wire, layer.wireCount, gl.LINES, [0.1, 0.12, 0.18, 0.55], 1, mvp);
          }
        } else if (spec.kind === "lines") {
          drawFlat(layer.pos, layer.count, gl.LINES, hexColor(spec.color).concat([1]), 1, mvp);
        } else {
          drawFlat(layer.pos, layer.count, gl.POINTS, hexColor(spec.color).concat([1]), spec.size || 3, mvp);
        }
      });
      document.body.setAttribute("data-viewer", "ok");
    }
    function bindAttribute(prog, name, buf, size) {
      var loc = gl.getAttribLocation(prog, name);
      if (loc < 0) return;
      gl.bindBuffer(gl.ARRAY_BUFFER, buf);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size || 3, gl.FLOAT, false, 0, 0);
    }
    function disableAttribute(prog, name) {
      var loc = gl.getAttribLocation(prog, name);
      if (loc >= 0) gl.disableVertexAttribArray(loc);
    }
    function drawFlat(buf, count, mode, rgba, size, mvp) {
      gl.useProgram(flatProgram);
      if (rgba[3] < 1) { gl.enable(gl.BLEND); gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA); }
      gl.uniformMatrix4fv(gl.getUniformLocation(flatProgram, "uMvp"), false, new Float32Array(mvp));
      gl.uniform4fv(gl.getUniformLocation(flatProgram, "uColor"), rgba);
      gl.uniform1f(gl.getUniformLocation(flatProgram, "uPointSize"), size * (window.devicePixelRatio || 1));
      bindAttribute(flatProgram, "aPos", buf);
      gl.drawArrays(mode, 0, count);
      if (rgba[3] < 1) gl.disable(gl.BLEND);
    }

    // ---- mouse ----
    var drag = null;
    canvas.addEventListener("contextmenu", function (ev) { ev.preventDefault(); });
    canvas.addEventListener("mousedown", function (ev) {
      drag = { x: ev.clientX, y: ev.clientY, pan: ev.shiftKey || ev.button === 2 };
      ev.preventDefault();
    });
    window.addEventListener("mouseup", function () { drag = null; });
    window.addEventListener("mousemove", function (ev) {
      if (!drag) return;
      var dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
      drag.x = ev.clientX; drag.y = ev.clientY;
      if (drag.pan) {
        var e = eye();
        var forward = normalize(sub(cam.target, e));
        var right = normalize(cross(forward, [0, 1, 0]));
        var up = cross(right, forward);
        var k = cam.distance / canvas.clientHeight;
        cam.target = add(cam.target, add(scale(right, -dx * k), scale(up, dy * k)));
      } else {
        cam.azimuth -= dx * 0.01;
        cam.elevation = Math.max(-1.55, Math.min(1.55, cam.elevation + dy * 0.01));
      }
      draw();
    });
    canvas.addEventListener("wheel", function (ev) {
      ev.preventDefault();
      cam.distance *= Math.exp(ev.deltaY * 0.001);
      cam.distance = Math.max(radius * 0.05, Math.min(radius * 50, cam.distance));
      draw();
    }, { passive: false });
    canvas.addEventListener("dblclick", function () { resetCamera(); draw(); });
    window.addEventListener("resize", draw);
    draw();
  }

  // Report a failure in the page instead of leaving a blank canvas.
  function safeStart() {
    try {
      start();
    } catch (err) {
      var status = document.getElementById("crustmesh-status");
      if (status) status.textContent = "The 3D view failed: " + (err && err.message ? err.message : err);
      document.body.setAttribute("data-viewer", "error");
      if (window.console) window.console.error(err);
    }
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", safeStart);
  else safeStart();
})();
