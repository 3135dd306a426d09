// The 3D replay of report.html: a perspective camera orbiting the run, the
// floor, the chassis as a box, the mecanum wheels as discs, the arm as links
// between joint origins, the task frame, the set point and any external force.
// Plain canvas 2D, no libraries, so the page works offline.
(function () {
  "use strict";
  var status = document.getElementById("status");
  var errors = 0;
  function noteError(msg) {
    errors += 1;
    status.dataset.errors = String(errors);
    status.textContent = "error: " + msg;
  }
  window.addEventListener("error", function (e) { noteError(e.message); });
  var consoleError = console.error;
  console.error = function () { noteError(Array.prototype.join.call(arguments, " ")); consoleError.apply(console, arguments); };
  var data = JSON.parse(document.getElementById("animation-data").textContent);
  var canvas = document.getElementById("scene");
  var ctx = canvas.getContext("2d");
  var select = document.getElementById("variant");
  var slider = document.getElementById("time");
  var playButton = document.getElementById("play");
  var clock = document.getElementById("clock");
  var run = data.runs[0];
  var frame = 0, playing = true, lastStamp = null, acc = 0, framesShown = 0;
  var cam = { az: -0.9, el: 0.45, dist: 1, target: [0, 0, 0.4] };

  data.runs.forEach(function (r, i) {
    var o = document.createElement("option");
    o.value = String(i);
    o.textContent = r.label;
    select.appendChild(o);
  });

  function fitCamera() {
    var b = run.bounds;
    cam.target = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, 0.4];
    cam.dist = Math.max(2.5, 1.6 * Math.max(b[1] - b[0], b[3] - b[2]) + 1.5);
  }
  function chooseRun(i) {
    run = data.runs[i];
    frame = 0;
    slider.max = String(run.frames.length - 1);
    fitCamera();
  }

  // World (S, z up) to screen.
  function project(p) {
    var ca = Math.cos(cam.az), sa = Math.sin(cam.az), ce = Math.cos(cam.el), se = Math.sin(cam.el);
    var eye = [cam.target[0] + cam.dist * ce * ca, cam.target[1] + cam.dist * ce * sa, cam.target[2] + cam.dist * se];
    var f = [cam.target[0] - eye[0], cam.target[1] - eye[1], cam.target[2] - eye[2]];
    var fn = Math.hypot(f[0], f[1], f[2]);
    f = [f[0] / fn, f[1] / fn, f[2] / fn];
    var r = [f[1], -f[0], 0];
    var rn = Math.hypot(r[0], r[1]);
    r = [r[0] / rn, r[1] / rn, 0];
    var u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    var d = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
    var z = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
    var x = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
    var y = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
    var s = 0.9 * canvas.height / Math.max(z, 0.05);
    return [canvas.width / 2 + s * x, canvas.height / 2 - s * y, z];
  }
  function line(a, b, color, width) {
    var p = project(a), q = project(b);
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(p[0], p[1]);
    ctx.lineTo(q[0], q[1]);
    ctx.stroke();
  }
  function polygon(points, fill, stroke) {
    ctx.beginPath();
    points.forEach(function (pt, i) {
      var p = project(pt);
      if (i === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]);
    });
    ctx.closePath();
    ctx.fillStyle = fill;
    ctx.fill();
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 1; ctx.stroke(); }
  }
  function dot(p, radius, color) {
    var s = project(p);
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.arc(s[0], s[1], radius, 0, 2 * Math.PI);
    ctx.fill();
  }
  function inBase(fr, v) {  // a point given in V (origin at the height h) to S
    var c = Math.cos(fr.base[2]), s = Math.sin(fr.base[2]);
    return [fr.base[0] + c * v[0] - s * v[1], fr.base[1] + s * v[0] + c * v[1], v[2] + data.geometry.base_height];
  }
  function path(points, color, width, dash) {
    ctx.setLineDash(dash || []);
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    points.forEach(function (pt, i) {
      var p = project(pt);
      if (i === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]);
    });
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function draw() {
    var fr = run.frames[frame];
    var g = data.geometry;
    ctx.fillStyle = "#f4f6f8";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    // Floor grid, 0.5 m.
    var b = run.bounds, x0 = Math.floor(b[0] - 1), x1 = Math.ceil(b[1] + 1), y0 = Math.floor(b[2] - 1), y1 = Math.ceil(b[3] + 1);
    for (var x = x0; x <= x1 + 1e-9; x += 0.5) line([x, y0, 0], [x, y1, 0], "#d5dbe1", 1);
    for (var y = y0; y <= y1 + 1e-9; y += 0.5) line([x0, y, 0], [x1, y, 0], "#d5dbe1", 1);
    line([0, 0, 0], [0.5, 0, 0], "#d33", 2);
    line([0, 0, 0], [0, 0.5, 0], "#3a3", 2);
    // Trails up to this frame: base, task frame, set point.
    var upto = run.frames.slice(0, frame + 1);
    if (g.has_base) path(upto.map(function (f) { return [f.base[0], f.base[1], 0.002]; }), "#7a8ea3", 2);
    path(run.frames.map(function (f) { return f.desired; }), "#e06666", 1, [5, 4]);
    path(upto.map(function (f) { return f.tool; }), "#3366cc", 1.5);
    if (g.has_base) {
      // Chassis box, faces drawn far to near.
      var L = g.chassis[0] / 2, W = g.chassis[1] / 2, z0 = g.chassis[2], z1 = g.chassis[3];
      var c = [[-L, -W, z0], [L, -W, z0], [L, W, z0], [-L, W, z0], [-L, -W, z1], [L, -W, z1], [L, W, z1], [-L, W, z1]]
        .map(function (v) { return inBase(fr, v); });
      var faces = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]];
      faces.map(function (f) {
        var depth = f.reduce(function (s, i) { return s + project(c[i])[2]; }, 0) / 4;
        return { f: f, depth: depth };
      }).sort(function (a, b2) { return b2.depth - a.depth; }).forEach(function (e, k) {
        polygon(e.f.map(function (i) { return c[i]; }), k === 5 ? "#5b6b7d" : "#8496a9", "#3d4a57");
      });
      // Wheels: discs in the x-z plane of V, with a spoke that turns with the wheel angle.
      g.wheels.forEach(function (w, i) {
        var pts = [];
        for (var k = 0; k < 16; k++) {
          var a = 2 * Math.PI * k / 16;
          pts.push(inBase(fr, [w[0] + w[3] * Math.cos(a), w[1], w[2] + w[3] * Math.sin(a)]));
        }
        polygon(pts, "#2b2b2b", "#000");
        var a0 = fr.wheel_angles ? fr.wheel_angles[i] : 0;
        line(inBase(fr, [w[0], w[1], w[2]]), inBase(fr, [w[0] + w[3] * Math.cos(a0), w[1], w[2] - w[3] * Math.sin(a0)]), "#ddd", 2);
      });
    }
    // Arm: links between the joint origins.
    for (var i = 1; i < fr.arm.length; i++) line(fr.arm[i - 1], fr.arm[i], "#f0f0f0", 9);
    for (i = 1; i < fr.arm.length; i++) line(fr.arm[i - 1], fr.arm[i], "#c47f17", 6);
    fr.arm.forEach(function (p) { dot(p, 3.5, "#333"); });
    dot(fr.tool, 5, "#3366cc");
    // Set point.
    var d = fr.desired;
    line([d[0] - 0.06, d[1], d[2]], [d[0] + 0.06, d[1], d[2]], "#cc0000", 2);
    line([d[0], d[1] - 0.06, d[2]], [d[0], d[1] + 0.06, d[2]], "#cc0000", 2);
    line([d[0], d[1], d[2] - 0.06], [d[0], d[1], d[2] + 0.06], "#cc0000", 2);
    // External force at the task frame, 100 N = 0.5 m.
    if (fr.force && Math.hypot(fr.force[0], fr.force[1], fr.force[2]) > 1e-6) {
      var tip = fr.tool, k2 = 0.005;
      var tail = [tip[0] - k2 * fr.force[0], tip[1] - k2 * fr.force[1], tip[2] - k2 * fr.force[2]];
      line(tail, tip, "#9c27b0", 4);
      dot(tip, 4, "#9c27b0");
    }
    ctx.fillStyle = "#222";
    ctx.font = "14px sans-serif";
    ctx.fillText(run.label + "   t = " + fr.t.toFixed(2) + " s", 12, 22);
    if (run.end_message) { ctx.fillStyle = "#b00"; ctx.fillText(run.end_message, 12, 42); }
    clock.textContent = fr.t.toFixed(2) + " s";
    slider.value = String(frame);
    framesShown += 1;
    status.dataset.frame = String(frame);
    status.dataset.drawn = String(framesShown);
    if (framesShown % 30 === 1) status.dataset.colors = String(distinctColors());
  }

  // How many distinct colours a sparse grid of the canvas holds (a blank canvas has 1).
  function distinctColors() {
    var img = ctx.getImageData(0, 0, canvas.width, canvas.height).data, seen = {}, count = 0;
    for (var y = 0; y < canvas.height; y += 7) {
      for (var x = 0; x < canvas.width; x += 7) {
        var i = 4 * (y * canvas.width + x), key = img[i] + "," + img[i + 1] + "," + img[i + 2];
        if (!seen[key]) { seen[key] = true; count += 1; }
      }
    }
    return count;
  }

  function tick(stamp) {
    if (lastStamp === null) lastStamp = stamp;
    var dt = Math.min(0.1, (stamp - lastStamp) / 1000);
    lastStamp = stamp;
    if (playing) {
      acc += dt * (run.fps || data.fps);
      var steps = Math.floor(acc);
      acc -= steps;
      if (steps > 0) frame = (frame + steps) % run.frames.length;
    }
    draw();
  }

  select.addEventListener("change", function () { chooseRun(Number(select.value)); });
  slider.addEventListener("input", function () { frame = Number(slider.value); playing = false; playButton.textContent = "play"; });
  playButton.addEventListener("click", function () { playing = !playing; playButton.textContent = playing ? "pause" : "play"; });
  var drag = null;
  canvas.addEventListener("mousedown", function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (!drag) return;
    cam.az -= 0.01 * (e.clientX - drag[0]);
    cam.el = Math.max(0.05, Math.min(1.5, cam.el + 0.01 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
  });
  canvas.addEventListener("wheel", function (e) { e.preventDefault(); cam.dist *= e.deltaY > 0 ? 1.1 : 0.9; }, { passive: false });

  chooseRun(0);
  status.dataset.errors = String(errors);
  status.textContent = "replay running";
  // A timer rather than requestAnimationFrame: it also runs in hidden and headless pages.
  draw();
  window.setInterval(function () { tick(window.performance.now()); }, 1000 / 60);
})();
