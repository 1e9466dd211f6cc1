// The 3-D view: foxglove.SceneUpdate entities rendered with three.js, placed
// through foxglove.FrameTransforms, "world" the fixed frame (z up, metres).
//
// Entities are kept by id: an entity replaces the one of the same id, a
// deletion removes by id (MATCHING_ID) or everything (ALL), a non-zero
// lifetime expires it. Primitives: triangles (indexed or not), lines (strip,
// loop, list; indexed or not; per-point colours; thickness in pixels when
// scale_invariant, else metres), spheres, cubes, cylinders (bottom/top
// scale), arrows. Texts and models are not drawn (counted in `skipped`).
// An entity whose frame does not resolve to "world" is hidden until it does.
//
// The camera: presets "workspace" (the devices: every platform_* and hand_*
// entity, the default), "scene" (the scene's meshes) and "hand:<g>" (follows
// hand_<g>/model, orbit kept); until the user moves the camera, the preset
// frames again whenever a device appears. The devices (hx_view's platform_*
// and hand_* entities) are drawn over the scene's meshes (devicesOnTop), so
// that no string or finger hides behind a table or a wall. Text primitives are drawn as HTML
// labels over the canvas (the devices' names), placed after each render.
//
// Live entities come 30 times a second; their geometries are disposed when
// replaced, their materials are cached by appearance, so that no shader is
// compiled again for a replaced entity.

import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { Line2 } from "three/addons/lines/Line2.js";
import { LineGeometry } from "three/addons/lines/LineGeometry.js";
import { LineMaterial } from "three/addons/lines/LineMaterial.js";
import { LineSegments2 } from "three/addons/lines/LineSegments2.js";
import { LineSegmentsGeometry } from "three/addons/lines/LineSegmentsGeometry.js";

export const FIXED_FRAME = "world";
export const BACKGROUND = 0x1b1f24;
const LINE_STRIP = 0;
const LINE_LOOP = 1;
const LINE_LIST = 2;
const DELETE_MATCHING_ID = 0;
const DELETE_ALL = 1;
const MAX_FRAME_DEPTH = 32;
const DEVICE_LAYER = 1;
const DEVICE_ENTITY = /^((?:platform|hand)_[a-z][a-z0-9_]{0,19})\//; // hx_view's device entities: platform_a/strings, hand_right/model

export class SceneView {
  constructor(canvas, labelLayer = null) {
    this.canvas = canvas;
    this.labelLayer = labelLayer;
    this.labels = new Map(); // entity key + index -> its label element
    this.preset = "workspace";
    this.autoFit = true; // until the user moves the camera
    this.fittedDevices = ""; // the device set the camera was last framed for
    this.followed = null; // the followed hand's last centre
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(BACKGROUND, 1);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.4, -1.6, 1.1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 0, 0.2);
    this.controls.update();
    this.controls.addEventListener("change", () => (this.dirty = true));
    this.controls.addEventListener("start", () => (this.autoFit = false));

    const sky = new THREE.HemisphereLight(0xe8eef8, 0x30343a, 2.2);
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(1, -2, 3);
    for (const light of [sky, sun]) {
      light.layers.enableAll(); // they light the devices' layer too
      this.scene.add(light);
    }
    this.devicesOnTop = true; // the devices drawn over the scene's meshes (render())
    const grid = new THREE.GridHelper(2, 20, 0x56606c, 0x343b44); // 2 m, 10 cm cells
    grid.rotation.x = Math.PI / 2; // the XY plane: world is z up
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.25));

    this.entitiesRoot = new THREE.Group();
    this.scene.add(this.entitiesRoot);
    this.entities = new Map(); // id -> { group, frameId, expiresMs }
    this.transforms = new Map(); // child frame -> { parent, matrix }
    this.materials = new Map(); // appearance key -> material
    this.unitSphere = new THREE.SphereGeometry(0.5, 20, 14);
    this.unitCube = new THREE.BoxGeometry(1, 1, 1);
    this.skipped = 0; // primitives not drawn (texts, models)
    this.unresolved = 0; // entities hidden in the last render: frame not connected to world
    this.renders = 0;
    this.pendingUpdates = [];
    this.fitted = false;
    this.dirty = true;
  }

  get entityCount() {
    return this.entities.size;
  }

  // ---- input ---------------------------------------------------------------

  // Updates are queued and applied when the view next draws: at 30 Hz a
  // live topic replaces the same entities every time, and building each one
  // (WebGL buffers) only to replace it before it is drawn kept software
  // WebGL busy enough to starve the page (3 frames/s in the browser test).
  // Entities are keyed by topic and id, as in Foxglove: a deletion of
  // "all" removes the entities of its own topic only.
  applySceneUpdate(update, topic = "") {
    this.pendingUpdates.push({ update, topic });
    this.dirty = true;
  }

  flushPendingUpdates(nowMs) {
    const updates = this.pendingUpdates;
    if (updates.length === 0) return;
    this.pendingUpdates = [];
    const lastBuild = new Map(); // entity key -> the last queued update that builds it
    updates.forEach(({ update, topic }, k) => {
      for (const e of update.entities ?? []) lastBuild.set(entityKey(topic, e.id), k);
    });
    updates.forEach(({ update, topic }, k) => this.applyNow(update, topic, nowMs, (key) => lastBuild.get(key) === k));
  }

  applyNow(update, topic, nowMs, builds) {
    for (const deletion of update.deletions ?? []) {
      if (deletion.type === DELETE_ALL) {
        for (const [key, entry] of [...this.entities]) if (entry.topic === topic) this.removeEntity(key);
      } else if (deletion.type === DELETE_MATCHING_ID) {
        this.removeEntity(entityKey(topic, deletion.id));
      }
    }
    for (const entity of update.entities ?? []) {
      const key = entityKey(topic, entity.id);
      if (!builds(key)) continue; // replaced by a later queued update
      this.removeEntity(key);
      const group = this.buildEntity(entity);
      group.matrixAutoUpdate = false;
      // hx_view's devices on a layer of their own, drawn after the scene's
      // meshes (render()): a string behind the table stays visible.
      if (DEVICE_ENTITY.test(entity.id)) group.traverse((object) => object.layers.set(DEVICE_LAYER));
      this.entitiesRoot.add(group);
      const lifetimeMs = Number(entity.lifetime?.sec ?? 0) * 1e3 + Number(entity.lifetime?.nsec ?? 0) / 1e6;
      this.entities.set(key, {
        topic,
        id: entity.id,
        group,
        frameId: entity.frame_id || FIXED_FRAME,
        expiresMs: lifetimeMs > 0 ? nowMs + lifetimeMs : Infinity,
        stampNs: BigInt(entity.timestamp?.sec ?? 0) * 1000000000n + BigInt(entity.timestamp?.nsec ?? 0),
        hasTriangles: (entity.triangles?.length ?? 0) > 0,
        device: DEVICE_ENTITY.exec(entity.id)?.[1] ?? null,
        texts: (entity.texts ?? []).map((t) => ({ text: t.text, color: t.color, position: t.pose.position })),
      });
    }
    if (!this.fitted && [...this.entities.values()].some((e) => e.hasTriangles)) this.fitPending = true;
    this.dirty = true;
  }

  applyFrameTransforms(message) {
    for (const t of message.transforms ?? []) {
      const matrix = new THREE.Matrix4().compose(
        new THREE.Vector3(t.translation.x, t.translation.y, t.translation.z),
        new THREE.Quaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w).normalize(),
        new THREE.Vector3(1, 1, 1),
      );
      this.transforms.set(t.child_frame_id, { parent: t.parent_frame_id, matrix });
    }
    this.dirty = true;
  }

  /// Removes the entities of `topic` stamped after `stampNs` (a replay sought
  /// back: what is newer than the new position goes; the next update redraws).
  removeNewerThan(topic, stampNs) {
    let removed = 0;
    for (const [key, entry] of [...this.entities])
      if (entry.topic === topic && entry.stampNs > stampNs) {
        this.removeEntity(key);
        ++removed;
      }
    return removed;
  }

  clear() {
    for (const id of [...this.entities.keys()]) this.removeEntity(id);
    this.transforms.clear();
    this.fitted = false;
    this.fittedDevices = ""; // framed again when the devices come back
    this.dirty = true;
  }

  removeEntity(id) {
    const entry = this.entities.get(id);
    if (!entry) return;
    this.entitiesRoot.remove(entry.group);
    entry.group.traverse((object) => {
      const geometry = object.geometry;
      if (geometry && geometry !== this.unitSphere && geometry !== this.unitCube) geometry.dispose();
    });
    this.entities.delete(id);
    for (const [labelKey, element] of [...this.labels])
      if (labelKey.startsWith(`${id}\u0001`)) {
        element.remove();
        this.labels.delete(labelKey);
      }
    this.dirty = true;
  }

  // ---- entities --------------------------------------------------------------

  buildEntity(entity) {
    const group = new THREE.Group();
    group.name = entity.id;
    for (const p of entity.triangles ?? []) group.add(this.buildTriangles(p));
    for (const p of entity.lines ?? []) {
      const line = this.buildLine(p);
      if (line) group.add(line);
    }
    for (const p of entity.spheres ?? []) group.add(this.posed(new THREE.Mesh(this.unitSphere, this.meshMaterial(p.color)), p.pose, p.size));
    for (const p of entity.cubes ?? []) group.add(this.posed(new THREE.Mesh(this.unitCube, this.meshMaterial(p.color)), p.pose, p.size));
    for (const p of entity.cylinders ?? []) {
      const geometry = new THREE.CylinderGeometry(0.5 * p.top_scale, 0.5 * p.bottom_scale, 1, 24);
      geometry.rotateX(Math.PI / 2); // three's cylinders stand on y, Foxglove's on z
      group.add(this.posed(new THREE.Mesh(geometry, this.meshMaterial(p.color)), p.pose, p.size));
    }
    for (const p of entity.arrows ?? []) group.add(this.buildArrow(p));
    this.skipped += (entity.texts?.length ?? 0) + (entity.models?.length ?? 0);
    return group;
  }

  posed(object, pose, size) {
    setPose(object, pose);
    if (size) object.scale.set(size.x || 1e-6, size.y || 1e-6, size.z || 1e-6);
    return object;
  }

  buildTriangles(p) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(pointsArray(p.points), 3));
    const perVertex = p.colors?.length === p.points.length && p.points.length > 0;
    geometry.setAttribute("color", new THREE.BufferAttribute(colorsArray(p.points.length, perVertex ? p.colors : null, p.color), 3));
    if (p.indices?.length > 0) geometry.setIndex(new THREE.BufferAttribute(Uint32Array.from(p.indices), 1));
    geometry.computeVertexNormals();
    const opacity = perVertex ? minAlpha(p.colors) : p.color.a;
    const mesh = new THREE.Mesh(geometry, this.cached(`tri:${quantize(opacity)}`, () =>
      new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide, ...transparency(opacity) })));
    setPose(mesh, p.pose);
    return mesh;
  }

  buildLine(p) {
    // The points in drawing order (indices, when given, pick them).
    let points = p.points;
    let colors = p.colors?.length === p.points.length ? p.colors : null;
    if (p.indices?.length > 0) {
      points = Array.from(p.indices, (i) => p.points[i]);
      if (colors) colors = Array.from(p.indices, (i) => p.colors[i]);
    }
    if (p.type === LINE_LOOP && points.length > 2) {
      points = [...points, points[0]];
      if (colors) colors = [...colors, colors[0]];
    }
    if (points.length < 2) return null;
    const opacity = colors ? minAlpha(colors) : p.color.a;
    const worldUnits = !p.scale_invariant;
    const width = p.thickness > 0 ? p.thickness : worldUnits ? 0.002 : 1.5;
    const material = this.cached(`line:${worldUnits}:${width}:${quantize(opacity)}`, () =>
      new LineMaterial({ vertexColors: true, linewidth: width, worldUnits, ...transparency(opacity) }));
    let positions = pointsArray(points);
    let rgb = colorsArray(points.length, colors, p.color);
    let object;
    if (p.type === LINE_LIST) {
      const even = points.length - (points.length % 2);
      positions = positions.subarray(0, even * 3);
      rgb = rgb.subarray(0, even * 3);
      const geometry = new LineSegmentsGeometry();
      geometry.setPositions(positions);
      geometry.setColors(rgb);
      object = new LineSegments2(geometry, material);
    } else {
      const geometry = new LineGeometry();
      geometry.setPositions(positions);
      geometry.setColors(rgb);
      object = new Line2(geometry, material);
    }
    object.computeLineDistances();
    setPose(object, p.pose);
    object.userData.points = points; // for projectLines (tests sample the drawn pixels there)
    object.userData.colors = colors ?? points.map(() => p.color);
    object.userData.type = p.type;
    return object;
  }

  buildArrow(p) {
    // Foxglove's arrow points along its pose's +x: a shaft then a head.
    const arrow = new THREE.Group();
    const material = this.meshMaterial(p.color);
    const shaft = new THREE.Mesh(new THREE.CylinderGeometry(p.shaft_diameter / 2, p.shaft_diameter / 2, p.shaft_length, 16), material);
    shaft.rotation.z = -Math.PI / 2;
    shaft.position.x = p.shaft_length / 2;
    const head = new THREE.Mesh(new THREE.ConeGeometry(p.head_diameter / 2, p.head_length, 16), material);
    head.rotation.z = -Math.PI / 2;
    head.position.x = p.shaft_length + p.head_length / 2;
    arrow.add(shaft, head);
    setPose(arrow, p.pose);
    arrow.userData.arrow = { length: p.shaft_length + p.head_length, shaft: p.shaft_length, color: p.color };
    return arrow;
  }

  meshMaterial(color) {
    const key = `mesh:${quantize(color.r)}:${quantize(color.g)}:${quantize(color.b)}:${quantize(color.a)}`;
    return this.cached(key, () =>
      new THREE.MeshLambertMaterial({ color: new THREE.Color().setRGB(color.r, color.g, color.b, THREE.SRGBColorSpace), ...transparency(color.a) }));
  }

  cached(key, make) {
    let material = this.materials.get(key);
    if (!material) {
      material = make();
      this.materials.set(key, material);
    }
    return material;
  }

  // ---- frames and drawing -----------------------------------------------------

  /// world_from_frame as a Matrix4, or null when `frameId` is not connected to world.
  worldFromFrame(frameId) {
    const matrix = new THREE.Matrix4();
    let frame = frameId;
    for (let depth = 0; depth < MAX_FRAME_DEPTH; ++depth) {
      if (frame === FIXED_FRAME) return matrix;
      const link = this.transforms.get(frame);
      if (!link) return null;
      matrix.premultiply(link.matrix);
      frame = link.parent;
    }
    return null; // a cycle
  }

  /// The camera preset: "workspace", "scene" or "hand:<g>"; frames at once.
  setPreset(preset) {
    this.preset = preset;
    this.autoFit = true;
    this.followed = null;
    this.fittedDevices = "";
    this.dirty = true;
  }

  /// The devices shown now: "platform_a", "hand_right", ...
  devices() {
    const names = new Set();
    for (const entry of this.entities.values()) if (entry.device) names.add(entry.device);
    return [...names].sort();
  }

  /// The world box of the entities `accept` picks (visible ones), or null.
  boxOf(accept) {
    const box = new THREE.Box3();
    for (const entry of this.entities.values()) if (entry.group.visible && accept(entry)) box.expandByObject(entry.group);
    return box.isEmpty() ? null : box;
  }

  presetBox() {
    if (this.preset === "scene") return this.boxOf((e) => e.hasTriangles);
    if (this.preset.startsWith("hand:")) {
      const hand = `hand_${this.preset.slice(5)}`;
      return this.boxOf((e) => e.device === hand);
    }
    return this.boxOf((e) => e.device !== null) ?? this.boxOf((e) => e.hasTriangles);
  }

  /// Frames `box` from the usual side, the whole of its bounding sphere in view.
  frameBox(box, margin = 1.15) {
    const center = box.getCenter(new THREE.Vector3());
    const radius = Math.max(0.05, 0.5 * box.getSize(new THREE.Vector3()).length());
    const vertical = THREE.MathUtils.degToRad(this.camera.fov);
    const horizontal = 2 * Math.atan(Math.tan(vertical / 2) * this.camera.aspect);
    const distance = (margin * radius) / Math.sin(Math.min(vertical, horizontal) / 2);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(0.8, -1.0, 0.7).normalize().multiplyScalar(distance));
    this.camera.near = Math.max(0.001, distance / 1000);
    this.camera.far = Math.max(100, distance * 20);
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  /// Frames the current preset; false when it has nothing to frame yet.
  fitCamera() {
    const box = this.presetBox();
    if (!box) return false;
    this.frameBox(box, this.preset.startsWith("hand:") ? 2.0 : 1.15);
    this.followed = box.getCenter(new THREE.Vector3());
    this.fittedBox = box.clone();
    return true;
  }

  /// Whether the preset's box has left the one last framed (by more than a
  /// tenth of its size): a device's pose or extent known only after the fit
  /// (its frame transform arriving after its entity) is framed again.
  outgrewFit() {
    if (!this.fittedBox || this.preset.startsWith("hand:")) return false;
    const box = this.presetBox();
    if (!box) return false;
    const slack = 0.1 * Math.max(0.05, this.fittedBox.getSize(new THREE.Vector3()).length());
    return !this.fittedBox.clone().expandByScalar(slack).containsBox(box);
  }

  /// The camera after the scene's entities are placed: the preset framed when
  /// the devices shown changed or outgrew the framed box (until the user
  /// moves the camera), and a
  /// followed hand kept at the centre (the orbit moves with it).
  placeCamera() {
    const devices = this.devices().join(",");
    if (this.autoFit && (devices !== this.fittedDevices || this.fitPending || this.outgrewFit())) {
      if (this.fitCamera()) {
        this.fittedDevices = devices;
        this.fitPending = false;
        this.fitted = true;
      }
    } else if (this.preset.startsWith("hand:") && this.followed) {
      const box = this.presetBox();
      if (box) {
        const center = box.getCenter(new THREE.Vector3());
        const delta = center.clone().sub(this.followed);
        this.camera.position.add(delta);
        this.controls.target.add(delta);
        this.followed = center;
        this.controls.update();
      }
    }
  }

  /// Canvas pixels (CSS px from its top left) of a world point, or null behind the camera.
  project(world) {
    const p = world.clone().project(this.camera);
    if (p.z < -1 || p.z > 1) return null;
    return [((p.x + 1) / 2) * this.canvas.clientWidth, ((1 - p.y) / 2) * this.canvas.clientHeight];
  }

  /// The lines of the entities whose id ends with `suffix`, projected as drawn
  /// now: for each entity, each line's points in canvas pixels and colour (sRGB 0..1).
  projectLines(suffix) {
    const out = [];
    for (const entry of this.entities.values()) {
      if (!entry.group.visible || !entry.id.endsWith(suffix)) continue;
      const lines = [];
      entry.group.traverse((object) => {
        if (!object.userData.points) return;
        lines.push({
          points: object.userData.points.map((q) => this.project(new THREE.Vector3(q.x, q.y, q.z).applyMatrix4(object.matrixWorld))),
          colors: object.userData.colors.map((c) => [c.r, c.g, c.b]),
        });
      });
      out.push({ id: entry.id, lines });
    }
    return out;
  }

  /// The arrows of the entities whose id ends with `suffix`: their tail, the
  /// shaft's middle and the head's base in canvas pixels, and their colour.
  projectArrows(suffix) {
    const out = [];
    for (const entry of this.entities.values()) {
      if (!entry.group.visible || !entry.id.endsWith(suffix)) continue;
      entry.group.traverse((object) => {
        const a = object.userData.arrow;
        if (!a) return;
        const at = (x) => this.project(new THREE.Vector3(x, 0, 0).applyMatrix4(object.matrixWorld));
        out.push({ id: entry.id, tail: at(0), middle: at(a.shaft / 2), head: at(a.shaft), tip: at(a.length), color: [a.color.r, a.color.g, a.color.b] });
      });
    }
    return out;
  }

  /// The cubes of the entities whose id ends with `suffix`, as drawn now:
  /// each one's centre (world, m) and its centre and 8 corners in canvas
  /// pixels, and its colour (sRGB 0..1).
  projectCubes(suffix) {
    const out = [];
    for (const entry of this.entities.values()) {
      if (!entry.group.visible || !entry.id.endsWith(suffix)) continue;
      entry.group.traverse((object) => {
        if (object.geometry !== this.unitCube) return;
        const at = (x, y, z) => this.project(new THREE.Vector3(x, y, z).applyMatrix4(object.matrixWorld));
        const corners = [];
        for (const x of [-0.5, 0.5]) for (const y of [-0.5, 0.5]) for (const z of [-0.5, 0.5]) corners.push(at(x, y, z));
        const centre = new THREE.Vector3().setFromMatrixPosition(object.matrixWorld);
        const c = object.material.color.getRGB({}, THREE.SRGBColorSpace);
        out.push({ id: entry.id, position: [centre.x, centre.y, centre.z], centre: at(0, 0, 0), corners, color: [c.r, c.g, c.b] });
      });
    }
    return out;
  }

  /// The text primitives as HTML labels over the canvas, where they project now.
  placeLabels() {
    if (!this.labelLayer) return;
    for (const [key, entry] of this.entities) {
      entry.texts.forEach((t, k) => {
        const labelKey = `${key}\u0001${k}`;
        let element = this.labels.get(labelKey);
        if (!element) {
          element = document.createElement("span");
          element.className = "label";
          this.labelLayer.appendChild(element);
          this.labels.set(labelKey, element);
        }
        element.textContent = t.text;
        element.style.color = `rgb(${255 * t.color.r}, ${255 * t.color.g}, ${255 * t.color.b})`;
        const at = entry.group.visible ? this.project(new THREE.Vector3(t.position.x, t.position.y, t.position.z).applyMatrix4(entry.group.matrixWorld)) : null;
        element.hidden = at === null;
        if (at) element.style.transform = `translate(${at[0].toFixed(1)}px, ${at[1].toFixed(1)}px) translate(-50%, -100%)`;
      });
    }
  }

  /// Draws when something changed; returns whether it drew.
  render(nowMs = performance.now()) {
    this.flushPendingUpdates(nowMs);
    for (const [id, entry] of this.entities) if (entry.expiresMs <= nowMs) this.removeEntity(id);
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x !== width || size.y !== height) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / Math.max(1, height);
      this.camera.updateProjectionMatrix();
      this.dirty = true;
    }
    if (!this.dirty) return false;
    this.dirty = false;
    let unresolved = 0;
    for (const entry of this.entities.values()) {
      const matrix = this.worldFromFrame(entry.frameId);
      entry.group.visible = matrix !== null;
      if (matrix) entry.group.matrix.copy(matrix);
      else ++unresolved;
    }
    this.unresolved = unresolved;
    this.entitiesRoot.updateMatrixWorld(true);
    this.placeCamera();
    // The scene (meshes, grid, axes), then the devices over it: their own
    // depth among themselves, none against the meshes when devicesOnTop.
    this.renderer.autoClear = false;
    this.renderer.clear();
    this.camera.layers.set(0);
    this.renderer.render(this.scene, this.camera);
    if (this.devicesOnTop) this.renderer.clearDepth();
    this.camera.layers.set(DEVICE_LAYER);
    this.renderer.render(this.scene, this.camera);
    this.camera.layers.set(0);
    this.placeLabels();
    ++this.renders;
    return true;
  }
}

function entityKey(topic, id) {
  return `${topic}\u0000${id}`;
}

function setPose(object, pose) {
  if (!pose) return;
  object.position.set(pose.position.x, pose.position.y, pose.position.z);
  const q = pose.orientation;
  if (q.x === 0 && q.y === 0 && q.z === 0 && q.w === 0) object.quaternion.identity();
  else object.quaternion.set(q.x, q.y, q.z, q.w).normalize();
}

function pointsArray(points) {
  const out = new Float32Array(points.length * 3);
  for (let i = 0; i < points.length; ++i) {
    out[3 * i] = points[i].x;
    out[3 * i + 1] = points[i].y;
    out[3 * i + 2] = points[i].z;
  }
  return out;
}

function colorsArray(count, colors, color) {
  const out = new Float32Array(count * 3);
  for (let i = 0; i < count; ++i) {
    const c = colors ? colors[i] : color;
    out[3 * i] = linearFromSrgb(c.r);
    out[3 * i + 1] = linearFromSrgb(c.g);
    out[3 * i + 2] = linearFromSrgb(c.b);
  }
  return out;
}

// Foxglove's colours are sRGB; three.js shades in linear sRGB.
function linearFromSrgb(c) {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

function minAlpha(colors) {
  let a = 1;
  for (const c of colors) a = Math.min(a, c.a);
  return a;
}

function transparency(opacity) {
  return opacity < 0.999 ? { transparent: true, opacity: Math.max(0, opacity), depthWrite: false } : {};
}

function quantize(v) {
  return Math.round(v * 255);
}
