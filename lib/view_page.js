// SPDX-License-Identifier: BSD-2-Clause
// view_page.js -- the player of mskview's page (embedded by lib/view.c after
// three.js and the data object MSK).  It draws what MSK holds: body
// transforms, path points, contact spheres, the ground scene and the feet's
// ground reactions as msk computed them; it computes no model geometry of
// its own.  The page's state is in #status (JSON) for tests, and
// window.MSKSTAT holds the live latencies and drawn-frame counts.
(function () {
"use strict";
var errors = [];
window.addEventListener("error", function (e) { errors.push(String(e.message)); });
function b64(s) {
	var bin = atob(s), n = bin.length, u = new Uint8Array(n), i;
	for (i = 0; i < n; i++) u[i] = bin.charCodeAt(i);
	return u.buffer;
}
var M = MSK, nb = M.bodies.length, nm = M.muscles.length, nl = M.ligaments.length, nel = nm + nl;
var X = new Float32Array(b64(M.X)), NP = new Uint16Array(b64(M.np));
// the path points: float32 as written, or packed (msk_view_pack_points in
// lib/view.c): per frame an origin, one step, 16-bit codes stored as
// differences from the previous frame's same point, deflated (low bytes,
// then high bytes)
function unpack(buf) {
	var u = new Uint8Array(buf), N = u.length / 2, P = new Float32Array(N), code = new Uint16Array(N);
	var org = new Float32Array(b64(M.pk.org)), st = M.pk.step, poff = new Int32Array(nel), pn = new Int32Array(nel);
	var p = 0, k, e, i, a, j, c;
	for (k = 0; k < M.n; k++)
		for (e = 0; e < nel; e++) {
			var n = NP[k * nel + e];
			for (i = 0; i < n; i++)
				for (a = 0; a < 3; a++) {
					j = (p + i) * 3 + a;
					c = u[j] | u[N + j] << 8;
					if (k > 0 && i < pn[e]) c = (c + code[(poff[e] + i) * 3 + a]) & 65535;
					code[j] = c;
					P[j] = org[k * 3 + a] + c * st;
				}
			poff[e] = p; pn[e] = n; p += n;
		}
	return P;
}
if (M.pk) {
	if (typeof DecompressionStream === "undefined") {
		document.getElementById("status").textContent = JSON.stringify({ errors: ["this browser has no DecompressionStream: the path points cannot be read"] });
		return;
	}
	new Response(new Blob([b64(M.pk.z)]).stream().pipeThrough(new DecompressionStream("deflate"))).arrayBuffer()
		.then(function (buf) { start(unpack(buf)); })
		.catch(function (e) { errors.push("path points: " + e); document.getElementById("status").textContent = JSON.stringify({ errors: errors }); });
} else start(new Float32Array(b64(M.P)));
function start(P) {
window.MSKPOINTS = P;   // the decoded path points, for tests
var LEN = new Float32Array(b64(M.len)), ACT = new Float32Array(b64(M.act)), FRC = new Float32Array(b64(M.force));
var nf = M.n, off = new Float64Array(nf + 1), k, e;
// start of each frame's points
for (k = 0; k < nf; k++) {
	var s = 0;
	for (e = 0; e < nel; e++) s += NP[k * nel + e];
	off[k + 1] = off[k] + s;
}
var q = {}, qs = location.search.replace(/^\?/, "").split("&");
for (k = 0; k < qs.length; k++) { var kv = qs[k].split("="); if (kv[0]) q[kv[0]] = decodeURIComponent(kv[1] || ""); }
var $ = function (id) { return document.getElementById(id); };
var W = window.innerWidth, H = window.innerHeight;
var renderer = new THREE.WebGLRenderer({ antialias: q.aa !== "0", preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(W, H);
renderer.setClearColor(0xf4f4f0);
$("view").appendChild(renderer.domElement);
var scene = new THREE.Scene();
var camera = new THREE.PerspectiveCamera(35, W / H, 0.01, 100);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888877, 0.9));
var sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(2, 3, 2);
scene.add(sun);
var grid = new THREE.GridHelper(4, 40, 0xbbbbbb, 0xdddddd);
scene.add(grid);
// bodies: a group per body, its matrix the body's pose in ground
var bodyG = [], boneMat = new THREE.MeshLambertMaterial({ color: 0xe8dcc4, transparent: true, opacity: 0.7 }), axes = [];
for (k = 0; k < nb; k++) {
	var g = new THREE.Group();
	g.matrixAutoUpdate = false;
	g.name = M.bodies[k];
	scene.add(g);
	bodyG.push(g);
	var ax = new THREE.AxesHelper(0.08);
	ax.visible = false;
	g.add(ax);
	axes.push(ax);
}
var Y = new THREE.Vector3(0, 1, 0);
M.shapes.forEach(function (s) {
	var a = new THREE.Vector3(s[1], s[2], s[3]), b = new THREE.Vector3(s[4], s[5], s[6]), r = s[7];
	var d = b.clone().sub(a), L = d.length(), g = bodyG[s[0]];
	if (L > 1e-9) {
		var cyl = new THREE.Mesh(new THREE.CylinderBufferGeometry(r, r, L, 16, 1, true), boneMat);
		cyl.position.copy(a.clone().add(b).multiplyScalar(0.5));
		cyl.quaternion.setFromUnitVectors(Y, d.clone().normalize());
		g.add(cyl);
		[a, b].forEach(function (c) {
			var sp = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 16, 12), boneMat);
			sp.position.copy(c);
			g.add(sp);
		});
	} else {
		var sp = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 16, 12), boneMat);
		sp.position.copy(a);
		g.add(sp);
	}
});
// contact spheres, on their bodies
var sphMat = new THREE.MeshLambertMaterial({ color: 0x406080, transparent: true, opacity: 0.6 }), sph = [];
M.spheres.forEach(function (c) {
	var sp = new THREE.Mesh(new THREE.SphereBufferGeometry(c[5], 16, 12), sphMat);
	sp.position.set(c[2], c[3], c[4]);
	sp.name = c[0];
	sp.userData.contact = 1;
	bodyG[c[1]].add(sp);
	sph.push(sp);
});
// the ground scene: the floor plane (the grid lies on it) and the boxes
var floor = null, boxes = [];
if (M.scene) {
	var sc = M.scene, nrm = new THREE.Vector3(sc.n[0], sc.n[1], sc.n[2]);
	floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(6, 6),
		new THREE.MeshLambertMaterial({ color: 0xc8c8b8, side: THREE.DoubleSide, transparent: true, opacity: 0.5 }));
	floor.name = "floor";
	floor.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), nrm);
	floor.position.set(sc.p0[0], sc.p0[1], sc.p0[2]);
	scene.add(floor);
	grid.quaternion.setFromUnitVectors(Y, nrm);
	grid.position.set(sc.p0[0], sc.p0[1] + 1e-3, sc.p0[2]);
	var boxMat = new THREE.MeshLambertMaterial({ color: 0xa08060 });
	sc.boxes.forEach(function (b, i) {
		var bx = new THREE.Mesh(new THREE.BoxBufferGeometry(b[3], b[4], b[5]), boxMat);
		bx.matrixAutoUpdate = false;
		bx.matrix.set(b[6], b[7], b[8], b[0], b[9], b[10], b[11], b[1], b[12], b[13], b[14], b[2], 0, 0, 0, 1);
		bx.name = "box" + i;
		scene.add(bx);
		boxes.push(bx);
	});
}
// the feet's ground reactions: an arrow per foot from the centre of
// pressure, 1 m per GRF_M newtons
var GRF = new Float32Array(b64(M.grf)), GRF_N = 1000, arrows = [];
if (M.hasGrf)
	for (k = 0; k < 2; k++) {
		var ar = new THREE.ArrowHelper(new THREE.Vector3(0, 1, 0), new THREE.Vector3(), 0.1, k ? 0x20a040 : 0xd04020, 0.05, 0.025);
		ar.name = k ? "grf_l" : "grf_r";
		ar.visible = false;
		scene.add(ar);
		arrows.push(ar);
	}
// paths: one line per muscle and ligament, positions rewritten each frame
var lines = [], MAXP = 96;
for (e = 0; e < nel; e++) {
	var geo = new THREE.BufferGeometry();
	geo.setAttribute("position", new THREE.BufferAttribute(new Float32Array(MAXP * 3), 3));
	var mat = new THREE.LineBasicMaterial({ color: e < nm ? 0x3050c0 : 0x208020, linewidth: 2 });
	var ln = new THREE.Line(geo, mat);
	ln.frustumCulled = false;
	ln.userData.el = e;
	scene.add(ln);
	lines.push(ln);
}
var picked = -1, cur = 0, colourBy = M.hasAct ? "act" : (M.hasForce ? "force" : "none");
var live = { X: null };
function frameData(k) {
	if (M.live) return live;
	return {
		t: M.t[k], X: X.subarray(k * nb * 12, (k + 1) * nb * 12), np: NP.subarray(k * nel, (k + 1) * nel),
		P: P.subarray(off[k] * 3, off[k + 1] * 3), len: LEN.subarray(k * nel, (k + 1) * nel),
		act: M.hasAct ? ACT.subarray(k * nm, (k + 1) * nm) : null,
		force: M.hasForce ? FRC.subarray(k * nm, (k + 1) * nm) : null,
		grf: M.hasGrf ? GRF.subarray(k * 12, (k + 1) * 12) : null
	};
}
var blue = new THREE.Color(0x3050c0), red = new THREE.Color(0xe02010);
function show(F) {
	var b, i, j, p = 0;
	if (!F || !F.X) return;
	for (b = 0; b < nb; b++) {
		var x = F.X, o = b * 12;
		bodyG[b].matrix.set(x[o], x[o + 1], x[o + 2], x[o + 9], x[o + 3], x[o + 4], x[o + 5], x[o + 10],
		                    x[o + 6], x[o + 7], x[o + 8], x[o + 11], 0, 0, 0, 1);
		bodyG[b].matrixWorldNeedsUpdate = true;
	}
	for (e = 0; e < nel; e++) {
		var n = F.np[e], arr = lines[e].geometry.attributes.position.array;
		for (j = 0; j < n * 3; j++) arr[j] = F.P[p * 3 + j];
		p += n;
		lines[e].geometry.setDrawRange(0, n);
		lines[e].geometry.attributes.position.needsUpdate = true;
		lines[e].geometry.computeBoundingSphere();
		if (e < nm) {
			var v = 0;
			if (colourBy === "act" && F.act) v = F.act[e];
			else if (colourBy === "force" && F.force) v = F.force[e] / (M.f0[e] || 1);
			v = Math.max(0, Math.min(1, v));
			lines[e].material.color.copy(blue).lerp(red, v);
		}
		if (e === picked) lines[e].material.color.setHex(0xff00ff);
	}
	for (i = 0; i < arrows.length; i++) {
		var g6 = F.grf ? F.grf.subarray(i * 6, i * 6 + 6) : null, fv = g6 ? new THREE.Vector3(g6[0], g6[1], g6[2]) : null;
		var L = fv ? fv.length() : 0;
		arrows[i].visible = L > 1;
		if (L > 1) {
			arrows[i].position.set(g6[3], g6[4], g6[5]);
			// (ArrowHelper.setDirection rounds a direction within 0.26 deg of
			// vertical to vertical)
			arrows[i].quaternion.setFromUnitVectors(Y, fv.divideScalar(L));
			arrows[i].setLength(L / GRF_N, Math.min(0.05, 0.3 * L / GRF_N), Math.min(0.025, 0.15 * L / GRF_N));
		}
	}
	$("time").textContent = "t = " + F.t.toFixed(3) + " s" + (M.live ? "" : "  frame " + cur + " / " + (nf - 1));
	if (picked >= 0) {
		var s = (picked < nm ? M.muscles[picked] : M.ligaments[picked - nm]) + ": length " + (F.len[picked] * 1000).toFixed(1) + " mm";
		if (picked < nm && F.act) s += ", activation " + F.act[picked].toFixed(3);
		if (picked < nm && F.force) s += ", force " + F.force[picked].toFixed(1) + " N";
		$("picked").textContent = s;
	} else $("picked").textContent = "";
	scene.updateMatrixWorld(true);
	dirty = true;
	status(F);
}
// the page's state for tests and scripts: read back from the drawn objects
function status(F) {
	var pos = {}, scr = {}, b, v = new THREE.Vector3();
	camera.updateMatrixWorld(true);
	for (b = 0; b < nb; b++) {
		v.setFromMatrixPosition(bodyG[b].matrixWorld);
		pos[M.bodies[b]] = [v.x, v.y, v.z];
		v.project(camera);
		scr[M.bodies[b]] = [Math.round((v.x + 1) / 2 * W), Math.round((1 - v.y) / 2 * H)];
	}
	var st = { bodies: nb - 1, shapes: M.shapes.length, muscles: nm, ligaments: nl, frames: M.live ? liveCount : nf,
		frame: cur, time: F.t, pos: pos, screen: scr, errors: errors, live: M.live };
	st.fps = fps;
	// the scene graph as drawn: contact spheres (world centres), floor,
	// boxes, and each arrow's force read back from its pose and length
	var cs = {}, ar = {}, w = new THREE.Vector3();
	sph.forEach(function (o) { o.getWorldPosition(w); cs[o.name] = [w.x, w.y, w.z]; });
	arrows.forEach(function (a) {
		var d = new THREE.Vector3(0, 1, 0).applyQuaternion(a.quaternion), L = a.cone.position.y * GRF_N;
		ar[a.name] = { visible: a.visible, o: [a.position.x, a.position.y, a.position.z], f: [d.x * L, d.y * L, d.z * L] };
	});
	st.contact = { spheres: sph.length, centres: cs, floor: floor ? 1 : 0, boxes: boxes.length, arrows: ar };
	if (floor) { floor.getWorldPosition(w); st.contact.floor_p = [w.x, w.y, w.z]; }
	st.contact.box_c = boxes.map(function (b) { b.updateMatrixWorld(true); w.setFromMatrixPosition(b.matrixWorld); return [w.x, w.y, w.z]; });
	if (M.live) { st.seq = F.seq; st.inorder = liveInOrder; st.ended = liveEnded; st.received = liveCount; st.lat_ms_mean = latN ? latSum / latN : null; st.lat_ms_max = latMax; }
	$("status").textContent = JSON.stringify(st);
}
// controls
var controls = THREE.OrbitControls ? new THREE.OrbitControls(camera, renderer.domElement) : null, dirty = true;
if (controls) controls.addEventListener("change", function () { dirty = true; });
// the camera looks at the bodies' centre in the first frame, from the front right
var ctr = new THREE.Vector3(0, 0.5, 0);
if (!M.live && nf) {
	ctr.set(0, 0, 0);
	for (k = 1; k < nb; k++) ctr.add(new THREE.Vector3(X[k * 12 + 9], X[k * 12 + 10], X[k * 12 + 11]));
	ctr.multiplyScalar(1 / Math.max(1, nb - 1));
}
camera.position.set(ctr.x + 1.8, ctr.y + 0.5, ctr.z + 2.4);
if (controls) { controls.target.copy(ctr); controls.update(); }
else camera.lookAt(ctr);
var playing = !M.live && !("frame" in q) && nf > 1, speed = 1, t0 = null, tstart = 0;
if ("speed" in q) speed = +q.speed || 1;
var scrub = $("scrub");
scrub.max = Math.max(0, nf - 1);
function setFrame(k) {
	cur = Math.max(0, Math.min(nf - 1, k | 0));
	scrub.value = cur;
	show(frameData(cur));
}
$("play").onclick = function () { playing = !playing; t0 = null; this.textContent = playing ? "pause" : "play"; };
$("play").textContent = playing ? "pause" : "play";
scrub.oninput = function () { playing = false; $("play").textContent = "play"; setFrame(+scrub.value); };
$("speed").onchange = function () { speed = +this.value || 1; t0 = null; };
$("speed").value = String(speed);
$("axes").onchange = function () { var on = this.checked; axes.forEach(function (a) { a.visible = on; }); dirty = true; };
$("colour").onchange = function () { colourBy = this.value; show(frameData(cur)); };
$("colour").value = colourBy;
var sel = $("muscle");
M.muscles.concat(M.ligaments).forEach(function (n, i) {
	var o = document.createElement("option"); o.value = i; o.textContent = n; sel.appendChild(o);
});
sel.onchange = function () { picked = +sel.value; show(frameData(cur)); };
var ray = new THREE.Raycaster();
ray.linePrecision = 0.01;
renderer.domElement.addEventListener("click", function (ev) {
	var r = renderer.domElement.getBoundingClientRect();
	var mv = new THREE.Vector2((ev.clientX - r.left) / r.width * 2 - 1, -(ev.clientY - r.top) / r.height * 2 + 1);
	ray.setFromCamera(mv, camera);
	var hit = ray.intersectObjects(lines);
	if (hit.length) { picked = hit[0].object.userData.el; sel.value = picked; show(frameData(cur)); }
});
window.addEventListener("resize", function () {
	W = window.innerWidth; H = window.innerHeight;
	camera.aspect = W / H; camera.updateProjectionMatrix(); renderer.setSize(W, H); dirty = true;
});
// live: frames from the server's event stream
var liveEnded = false, latN = 0, latSum = 0, latMax = 0;
var liveCount = 0, liveInOrder = true, lastSeq = -1, fps = 0, nframes = 0, tfps = performance.now();
// the states are pulled once the page has drawn its first frame (the
// shaders compiled), so that a replay starts when the page can show it:
// /state?after=N answers with the newest state after the N-th, and the page
// asks again when it has drawn it, so a slow page skips states instead of
// queueing them (?sse=1: the server's event stream /stream instead)
var evSeen = 0, polls = 0;
function take(F) {
	if (q.debug) console.log("msk state " + F.seq);
	if (F.seq <= lastSeq) liveInOrder = false;
	lastSeq = F.seq;
	liveCount++;
	live = F;
	livePending = true;
	// a page that is not animating (a still) draws at once
	if ("frame" in q) drawLive();
}
function ended() { liveEnded = true; if (livePending) drawLive(); status(live.X ? live : { t: 0, X: null }); }
function poll() {
	if (liveEnded || polls++ > 1e7) return;
	fetch("/state?after=" + evSeen, { cache: "no-store" }).then(function (r) { return r.json(); }).then(function (F) {
		if (F.end) return ended();
		if (F.ev !== undefined) { evSeen = F.ev; take(F); }
		if (!livePending) poll();   // else drawLive asks for the next
	}).catch(function (e) { errors.push("state: " + e); setTimeout(poll, 1000); });
}
function openStream() {
	$("scrub").style.display = "none"; $("play").style.display = "none";
	if (!q.sse) { poll(); return; }
	var es = new EventSource("/stream");
	es.addEventListener("end", function () { es.close(); ended(); });
	es.onerror = function () { if (q.debug) console.log("msk stream error " + es.readyState); };
	es.onmessage = function (ev) { take(JSON.parse(ev.data)); };
}
// the newest state drawn; its latency from publication (the msk_state_t's
// utime, the publisher's wall clock) to the end of the drawing, on the
// page's wall clock (same machine: the same clock)
var MSKSTAT = window.MSKSTAT = { lat: [], drawn: 0, frames: 0, seqs: [], draw: function () { draw(); } }, livePending = false;
function drawLive() {
	show(live);
	draw();
	livePending = false;
	var lat = (performance.timeOrigin + performance.now()) - live.utime / 1000;
	latN++; latSum += lat; if (lat > latMax) latMax = lat;
	MSKSTAT.drawn++;
	if (MSKSTAT.lat.length < 100000) {
		MSKSTAT.lat.push(lat); MSKSTAT.seqs.push(live.seq);
		// ?sync=1: wait for the pixels (a one-pixel read makes the GPU
		// process finish the frame): publication to pixels drawn
		if (q.sync) {
			var gl = renderer.getContext(), px = new Uint8Array(4);
			gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
			MSKSTAT.latpx = MSKSTAT.latpx || [];
			MSKSTAT.latpx.push((performance.timeOrigin + performance.now()) - live.utime / 1000);
		}
	}
	status(live);
	if (!q.sse) poll();
}
function draw() { renderer.render(scene, camera); nframes++; MSKSTAT.frames++; dirty = false; }
function tick(now) {
	if (playing && nf > 1) {
		if (t0 === null) { t0 = now; tstart = M.t[cur]; }
		var t = tstart + (now - t0) / 1000 * speed, k = cur;
		if (t > M.t[nf - 1]) { t0 = now; tstart = M.t[0]; k = 0; t = M.t[0]; }
		while (k + 1 < nf && M.t[k + 1] <= t) k++;
		if (k !== cur) setFrame(k);
	}
	if (controls) controls.update();
	// drawn on demand: a new state, a new frame, the camera moved (a
	// software renderer spends its time on frames nobody needs otherwise)
	if (livePending) drawLive();
	else if (dirty) draw();
	if (now - tfps > 1000) { fps = nframes * 1000 / (now - tfps); nframes = 0; tfps = now; $("fps").textContent = fps.toFixed(0) + " fps"; if (!M.live || live.X) status(frameData(cur)); }
	requestAnimationFrame(tick);
}
if (!M.live) setFrame("frame" in q ? (+q.frame < 0 ? nf - 1 : +q.frame) : 0);
else status({ t: 0, X: null });
draw();
if (M.live) {
	var gl0 = renderer.getContext();
	gl0.readPixels(0, 0, 1, 1, gl0.RGBA, gl0.UNSIGNED_BYTE, new Uint8Array(4));
	openStream();
}
// ?frame=K: a still (images, tests): drawn once, no animation loop
if (!("frame" in q)) requestAnimationFrame(tick);
}
})();
