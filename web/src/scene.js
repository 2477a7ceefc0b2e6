// The 3D view: one box per node oriented by its quaternion, and for body
// presets a skeleton chained from the pelvis by the segment orientations.
// World frame z up (the SDK's earth frame), x forward, y to the left.
import * as THREE from 'three';
import { segmentOf } from './segments.js';

// Segment lengths (m) and where each chain starts.
const LENGTH = { thigh: 0.45, shank: 0.43, foot: 0.18, pelvisHalfWidth: 0.1 };
const PELVIS_HEIGHT = 1.0;

export class SceneView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.renderer.domElement.dataset.testid = 'scene-canvas';
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf8fafc);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 50);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(2.6, 1.6, 1.4);
    this.camera.lookAt(0, 0, 0.6);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.9);
    sun.position.set(3, 2, 4);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(4, 20, 0x9aa5b1, 0xd9e2ec);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor here is x-y
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.3));
    this.boxes = new Map();  // addr -> { mesh, segment, index }
    this.bones = new THREE.LineSegments(
      new THREE.BufferGeometry().setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(8 * 2 * 3), 3)),
      new THREE.LineBasicMaterial({ color: 0x1f2933 }),
    );
    this.scene.add(this.bones);
    this.resize();
    window.addEventListener('resize', () => { this.resize(); this.render(); });
  }

  resize() {
    const w = this.container.clientWidth || 600;
    const h = this.container.clientHeight || 420;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  box(node) {
    let entry = this.boxes.get(node.addr);
    if (!entry) {
      const segment = segmentOf(node.label);
      const size = segment && segment.startsWith('foot') ? [0.12, 0.06, 0.03] : [0.06, 0.09, 0.025];
      const color = new THREE.Color().setHSL((this.boxes.size * 0.13) % 1, 0.65, 0.5);
      const mesh = new THREE.Mesh(new THREE.BoxGeometry(...size), new THREE.MeshLambertMaterial({ color }));
      mesh.add(new THREE.AxesHelper(0.08));
      this.scene.add(mesh);
      entry = { mesh, segment, index: this.boxes.size };
      this.boxes.set(node.addr, entry);
    }
    if (entry.segment === null) entry.segment = segmentOf(node.label);
    return entry;
  }

  // nodes: the latest frame's nodes ({addr, label, q:[w,x,y,z]}).
  update(nodes) {
    const quat = {};
    for (const node of nodes) {
      if (!node.q) continue;
      const entry = this.box(node);
      const [w, x, y, z] = node.q;
      entry.mesh.quaternion.set(x, y, z, w);
      if (entry.segment) quat[entry.segment] = entry.mesh.quaternion;
    }
    const joints = this.skeleton(quat);
    let grid = 0;
    for (const entry of this.boxes.values()) {
      const place = entry.segment && joints.mid[entry.segment];
      if (place) {
        entry.mesh.position.copy(place);
      } else {
        // Not a body segment: a row of boxes beside the body.
        entry.mesh.position.set(-0.6, -1.2 + 0.25 * (grid % 10), 0.3 + 0.3 * Math.floor(grid / 10));
        ++grid;
      }
    }
  }

  // Chains pelvis -> thigh -> shank -> foot with each segment's own
  // orientation; segments without a node keep the standing pose.
  skeleton(q) {
    const identity = new THREE.Quaternion();
    const along = (segment, v) => v.clone().applyQuaternion(q[segment] || identity);
    const root = new THREE.Vector3(0, 0, PELVIS_HEIGHT);
    const mid = { pelvis: root.clone() };
    const points = [];
    for (const side of ['l', 'r']) {
      const hip = root.clone().add(along('pelvis', new THREE.Vector3(0, side === 'l' ? LENGTH.pelvisHalfWidth : -LENGTH.pelvisHalfWidth, 0)));
      const knee = hip.clone().add(along(`thigh_${side}`, new THREE.Vector3(0, 0, -LENGTH.thigh)));
      const ankle = knee.clone().add(along(`shank_${side}`, new THREE.Vector3(0, 0, -LENGTH.shank)));
      const toe = ankle.clone().add(along(`foot_${side}`, new THREE.Vector3(LENGTH.foot, 0, 0)));
      mid[`thigh_${side}`] = hip.clone().lerp(knee, 0.5);
      mid[`shank_${side}`] = knee.clone().lerp(ankle, 0.5);
      mid[`foot_${side}`] = ankle.clone().lerp(toe, 0.5);
      points.push(root, hip, hip, knee, knee, ankle, ankle, toe);
    }
    const positions = this.bones.geometry.attributes.position;
    points.forEach((p, i) => positions.setXYZ(i, p.x, p.y, p.z));
    positions.needsUpdate = true;
    return { mid };
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
