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

export class SceneView {
  constructor(canvas) {
    this.canvas = canvas;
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

    this.scene.add(new THREE.HemisphereLight(0xe8eef8, 0x30343a, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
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
      this.entitiesRoot.add(group);
      const lifetimeMs = Number(entity.lifetime?.sec ?? 0) * 1e3 + Number(entity.lifetime?.nsec ?? 0) / 1e6;
      this.entities.set(key, {
        topic,
        group,
        frameId: entity.frame_id || FIXED_FRAME,
        expiresMs: lifetimeMs > 0 ? nowMs + lifetimeMs : Infinity,
        hasTriangles: (entity.triangles?.length ?? 0) > 0,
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

  clear() {
    for (const id of [...this.entities.keys()]) this.removeEntity(id);
    this.transforms.clear();
    this.fitted = false;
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

  fitCamera() {
    const box = new THREE.Box3();
    for (const entry of this.entities.values()) if (entry.hasTriangles && entry.group.visible) box.expandByObject(entry.group);
    if (box.isEmpty()) return false;
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length();
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(0.8, -1.0, 0.7).normalize().multiplyScalar(Math.max(0.3, size * 1.6)));
    this.camera.near = Math.max(0.001, size / 1000);
    this.camera.far = Math.max(100, size * 20);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    return true;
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
    if (this.fitPending && this.fitCamera()) {
      this.fitPending = false;
      this.fitted = true;
    }
    this.renderer.render(this.scene, this.camera);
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
