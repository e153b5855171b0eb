/**
 * The 3D view (three.js): the arm as solid links with joint cylinders, a base and a pen, on a
 * centimetre ground grid, with the base and tool frame axes, z up as robots are drawn, and an orbit
 * camera. It shows the followed arm solid and the commanded arm as a translucent ghost, the target
 * and the planned and traced pen paths on the paper.
 *
 * The link placement comes from the kinematics' frames (forwardFrames: shoulder, elbow, wrist,
 * pen), so this file draws and never does arm maths. It renders only when something changed.
 */
import {
  AmbientLight,
  AxesHelper,
  BoxGeometry,
  BufferGeometry,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  DynamicDrawUsage,
  Float32BufferAttribute,
  GridHelper,
  Group,
  Line,
  LineBasicMaterial,
  LineDashedMaterial,
  Matrix4,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  RingGeometry,
  Scene,
  WebGLRenderer,
  type Material,
} from 'three';
import type { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { ArmModel, JointVector, Pose } from '../../src/arm';
import { forwardFrames } from '../../src/kinematics';
import { homeView, orbitControls } from './orbit';
import { simplifyPath, type PathColumns } from './decimate';

/** Height of the arm's links above the paper, cm. */
const LINK_Z = 3;
const LINK_COLORS = [0x2563eb, 0x0891b2, 0x7c3aed];
/**
 * How far (cm) the drawn planned path may be from the full one. From the nearest the camera can
 * come (ORBIT_MIN_DISTANCE, 5 cm, fov 40 degrees) the view is 2 * 5 * tan(20 deg) = 3.6 cm tall,
 * so 0.002 cm is under 0.6 px of a 1000 px tall view: nothing a zoom can show.
 */
export const PATH_TOL_CM = 0.002;

export interface PathPoint {
  readonly x: number;
  readonly y: number;
}

interface ArmMeshes {
  root: Group;
  frames: Group[]; // 5 groups, matrices set from forwardFrames
  links: Mesh[];
  joints: Mesh[];
  materials: Material[];
}

export class View3D {
  readonly canvas: HTMLCanvasElement;
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(40, 1, 0.5, 500);
  private readonly controls: OrbitControls;
  private arm: ArmModel | null = null;
  private solid: ArmMeshes | null = null;
  private ghost: ArmMeshes | null = null;
  private readonly target = new Group();
  private readonly planned: Line;
  private readonly traced: Line;
  private dirty = true;
  private shownPlanned: PathColumns | null = null;
  private shownTraced: readonly PathPoint[] | null = null;
  /** The user orbited or zoomed: resizing no longer re-frames the camera. */
  private userMoved = false;
  private readonly tmp = new Matrix4();
  private readonly resizeObserver: ResizeObserver;
  private readonly resetButton: HTMLButtonElement;

  constructor(private readonly host: HTMLElement) {
    // On a software rasteriser (no GPU: SwiftShader, llvmpipe) multisampling and high-DPI pixels
    // cost whole frames of CPU; draw plainer there so playback keeps the display's rate.
    const software = isSoftwareGL();
    this.renderer = new WebGLRenderer({ antialias: !software, preserveDrawingBuffer: true, alpha: false });
    this.renderer.setPixelRatio(software ? 1 : Math.min(2, window.devicePixelRatio || 1));
    this.canvas = this.renderer.domElement;
    this.canvas.dataset.renderer = software ? 'software' : 'gpu';
    this.canvas.id = 'view3d-canvas';
    this.renderer.setClearColor(new Color(0xf8fafc));
    this.canvas.setAttribute('aria-label', '3D view of the arm: drag to orbit, scroll to zoom');
    this.canvas.setAttribute('role', 'img');
    this.canvas.tabIndex = 0;
    host.appendChild(this.canvas);
    // The way back from any orbit, pan or zoom (and the only one on a touch screen).
    this.resetButton = document.createElement('button');
    this.resetButton.type = 'button';
    this.resetButton.id = 'view3d-reset';
    this.resetButton.className = 'view-reset';
    this.resetButton.textContent = 'Reset view';
    this.resetButton.addEventListener('click', () => this.resetView());
    host.appendChild(this.resetButton);

    this.camera.up.set(0, 0, 1);
    this.camera.position.set(10, -24, 21);
    this.controls = orbitControls(this.camera, this.canvas);
    this.controls.listenToKeyEvents(this.canvas);
    this.controls.addEventListener('change', () => this.invalidate());
    this.controls.addEventListener('start', () => (this.userMoved = true));
    this.controls.update();

    this.scene.add(new AmbientLight(0xffffff, 1.4));
    const sun = new DirectionalLight(0xffffff, 2.2);
    sun.position.set(20, -30, 50);
    this.scene.add(sun);

    // Ground: 1 cm grid with 5 cm major lines, in the xy plane (GridHelper is in xz: turn it).
    const minor = new GridHelper(60, 60, 0xe2e8f0, 0xe2e8f0);
    const major = new GridHelper(60, 12, 0x94a3b8, 0xcbd5e1);
    for (const g of [minor, major]) {
      g.rotation.x = Math.PI / 2;
      this.scene.add(g);
    }
    major.position.z = 0.01;
    const baseAxes = new AxesHelper(6);
    baseAxes.position.z = 0.02;
    this.scene.add(baseAxes);

    // Target: a ring on the paper and a short arrow for phi.
    const ring = new Mesh(new RingGeometry(0.6, 0.9, 32), new MeshStandardMaterial({ color: 0xdc2626 }));
    const arrow = new Mesh(new BoxGeometry(2.2, 0.25, 0.05), new MeshStandardMaterial({ color: 0xdc2626 }));
    arrow.position.x = 1.8;
    this.target.add(ring, arrow);
    this.target.position.z = 0.03;
    this.scene.add(this.target);

    this.planned = new Line(
      new BufferGeometry(),
      new LineDashedMaterial({ color: 0x2563eb, dashSize: 0.6, gapSize: 0.4 }),
    );
    this.traced = new Line(new BufferGeometry(), new LineBasicMaterial({ color: 0xea580c }));
    this.scene.add(this.planned, this.traced);

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(host);
    this.resize();
  }

  /** Build the arm's meshes for a model (link lengths change the geometry). */
  setArm(arm: ArmModel): void {
    if (this.arm === arm) return;
    this.arm = arm;
    for (const a of [this.solid, this.ghost]) if (a) this.disposeArm(a);
    this.solid = this.buildArm(arm, false);
    this.ghost = this.buildArm(arm, true);
    this.ghost.root.visible = false;
    this.scene.add(this.solid.root, this.ghost.root);
    if (!this.userMoved) this.frame();
    this.invalidate();
  }

  /** Joint angles of the followed arm (solid) and of the commanded arm (ghost; null hides it). */
  setJoints(followed: JointVector, commanded: JointVector | null): void {
    if (!this.arm || !this.solid || !this.ghost) return;
    this.place(this.solid, followed);
    const show = commanded !== null && commanded.some((v, i) => Math.abs(v - followed[i]!) > 0.002);
    this.ghost.root.visible = show;
    if (show) this.place(this.ghost, commanded);
    this.invalidate();
  }

  setTarget(pose: Pose | null, reachable: boolean): void {
    this.target.visible = pose !== null;
    if (pose) {
      this.target.position.set(pose.x, pose.y, 0.03);
      this.target.rotation.z = pose.phi;
      const color = reachable ? 0x16a34a : 0xdc2626;
      for (const c of this.target.children)
        ((c as Mesh).material as MeshStandardMaterial).color.setHex(color);
    }
    this.invalidate();
  }

  /** The planned pen path (dashed) and the traced path of the last move, on the paper. */
  setPaths(planned: PathColumns, traced: readonly PathPoint[]): void {
    // While a move plays only the trace grows: the planned line is rebuilt only when it changed.
    if (planned !== this.shownPlanned) {
      this.shownPlanned = planned;
      // Simplified once per plan (a 300 s move has 15,001 points): fewer points to upload and
      // measure for the dashes, and to draw every frame.
      setLine(this.planned, simplifyPath(planned, PATH_TOL_CM), 0.05);
      this.planned.computeLineDistances();
      this.invalidate();
    }
    if (traced !== this.shownTraced) {
      this.shownTraced = traced;
      setLine(this.traced, traced, 0.06);
      this.invalidate();
    }
  }

  /** Back to the view the page starts with: the arm's reach framed from the front, above. */
  resetView(): void {
    this.userMoved = false;
    this.frame();
    this.invalidate();
  }

  /** The materials are being compiled (prewarm): frames wait. */
  private prewarming = false;

  invalidate(): void {
    this.dirty = true;
  }

  /**
   * Compile every material now (the ghost and the path lines are hidden at start), so the first
   * move does not stall on shader compilation; in the background where the browser can.
   */
  async prewarm(): Promise<void> {
    const ghost = this.ghost?.root;
    const hidden = [ghost, this.planned, this.traced].filter((o) => o && !o.visible);
    for (const o of hidden) o!.visible = true;
    // While the hidden objects are shown for the compiler, no frame is drawn (it would show them).
    this.prewarming = true;
    try {
      await this.renderer.compileAsync(this.scene, this.camera);
    } finally {
      for (const o of hidden) o!.visible = false;
      this.prewarming = false;
      this.invalidate();
    }
  }

  /** Draw if anything changed since the last frame; returns whether it drew. */
  render(): boolean {
    if (!this.dirty || this.prewarming) return false;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    return true;
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    this.controls.dispose();
    this.renderer.dispose();
  }

  private resize(): void {
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (!this.userMoved) this.frame();
    this.invalidate();
    this.render();
  }

  /** Place the camera so the arm's reach fits the view whatever its aspect (until the user orbits). */
  private frame(): void {
    const reach = this.arm ? this.arm.links[0] + this.arm.links[1] + this.arm.links[2] : 22;
    const radius = reach * 0.92;
    const vfov = (this.camera.fov * Math.PI) / 180;
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * this.camera.aspect);
    const dist = radius / Math.sin(Math.min(vfov, hfov) / 2);
    homeView(this.camera, this.controls, dist);
  }

  private buildArm(arm: ArmModel, ghost: boolean): ArmMeshes {
    const materials: Material[] = [];
    const mat = (color: number) => {
      const m = new MeshStandardMaterial({
        color,
        roughness: 0.55,
        metalness: 0.1,
        transparent: ghost,
        opacity: ghost ? 0.28 : 1,
        depthWrite: !ghost,
      });
      materials.push(m);
      return m;
    };
    const root = new Group();
    const frames: Group[] = [];
    for (let i = 0; i < 5; i++) {
      const g = new Group();
      g.matrixAutoUpdate = false;
      frames.push(g);
      root.add(g);
    }
    // Base: a column under the shoulder (drawn for the solid arm only).
    if (!ghost) {
      const base = new Mesh(new CylinderGeometry(2.2, 2.6, LINK_Z - 0.6, 40), mat(0x334155));
      base.rotation.x = Math.PI / 2;
      base.position.z = (LINK_Z - 0.6) / 2;
      root.add(base);
    }
    const links: Mesh[] = [];
    const joints: Mesh[] = [];
    for (let i = 0; i < 3; i++) {
      const a = arm.links[i]!;
      const width = [1.6, 1.3, 0.9][i]!;
      const link = new Mesh(new BoxGeometry(a, width, 0.8), mat(LINK_COLORS[i]!));
      link.position.set(a / 2, 0, LINK_Z + i * 0.9);
      frames[i + 1]!.add(link);
      links.push(link);
      const joint = new Mesh(new CylinderGeometry(width * 0.75, width * 0.75, 1.3, 32), mat(0x0f172a));
      joint.rotation.x = Math.PI / 2;
      joint.position.z = LINK_Z + i * 0.9;
      frames[i + 1]!.add(joint);
      joints.push(joint);
    }
    // Pen: a holder down to the paper and a cone tip, at the tool frame.
    const penZ = LINK_Z + 1.8;
    const holder = new Mesh(new CylinderGeometry(0.35, 0.35, penZ - 0.9, 16), mat(0xf59e0b));
    holder.rotation.x = Math.PI / 2;
    holder.position.z = 0.9 + (penZ - 0.9) / 2;
    const tip = new Mesh(new ConeGeometry(0.35, 0.9, 16), mat(0x111827));
    tip.rotation.x = -Math.PI / 2;
    tip.position.z = 0.45;
    frames[4]!.add(holder, tip);
    if (!ghost) {
      const toolAxes = new AxesHelper(3.5);
      toolAxes.position.z = penZ;
      frames[4]!.add(toolAxes);
    }
    return { root, frames, links, joints, materials };
  }

  private place(a: ArmMeshes, q: JointVector): void {
    const frames = forwardFrames(this.arm!, q);
    for (let i = 0; i < 5; i++) {
      this.tmp.fromArray(frames[i]!);
      const g = a.frames[i]!;
      g.matrix.copy(this.tmp);
      g.matrixWorldNeedsUpdate = true;
    }
  }

  private disposeArm(a: ArmMeshes): void {
    this.scene.remove(a.root);
    a.root.traverse((o) => {
      if (o instanceof Mesh) o.geometry.dispose();
    });
    for (const m of a.materials) m.dispose();
  }
}

/** Whether WebGL is rasterised in software (no GPU). */
function isSoftwareGL(): boolean {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|software|softpipe/i.test(name);
  } catch {
    return false;
  }
}

/**
 * The points of a line, written into its position buffer in place while they fit (a trace grows by
 * a point a frame: one buffer, updated, instead of a new GPU buffer every frame); a buffer twice as
 * large when they do not.
 */
function setLine(line: Line, pts: readonly PathPoint[], z: number): void {
  const g = line.geometry;
  let attr = g.getAttribute('position') as Float32BufferAttribute | undefined;
  if (!attr || attr.count < pts.length) {
    attr = new Float32BufferAttribute(new Float32Array(Math.max(64, 2 * pts.length) * 3), 3);
    attr.setUsage(DynamicDrawUsage);
    g.setAttribute('position', attr);
  }
  const arr = attr.array as Float32Array;
  for (let i = 0; i < pts.length; i++) {
    arr[i * 3] = pts[i]!.x;
    arr[i * 3 + 1] = pts[i]!.y;
    arr[i * 3 + 2] = z;
  }
  attr.clearUpdateRanges();
  attr.addUpdateRange(0, pts.length * 3);
  attr.needsUpdate = true;
  g.setDrawRange(0, pts.length);
  g.computeBoundingSphere();
  line.visible = pts.length > 1;
}
