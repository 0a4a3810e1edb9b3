// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// One episode's 3-D view: the robot from its URDF (or the point robot's sphere), the obstacles of the true scene
// (people in their own colour) and the perceived one (wireframe), the tool path of the path followed and of the
// earlier ones, the executed tool trace, and the links in contact highlighted.
import * as THREE from 'three';
import {OrbitControls} from 'three/examples/jsm/controls/OrbitControls.js';
import {STLLoader} from 'three/examples/jsm/loaders/STLLoader.js';
import {ColladaLoader} from 'three/examples/jsm/loaders/ColladaLoader.js';
import {OBJLoader} from 'three/examples/jsm/loaders/OBJLoader.js';
import {Line2} from 'three/examples/jsm/lines/Line2.js';
import {LineGeometry} from 'three/examples/jsm/lines/LineGeometry.js';
import {LineMaterial} from 'three/examples/jsm/lines/LineMaterial.js';
import URDFLoader from 'urdf-loader';

import {shapeAt} from './replay.js';
import {collidingLinksAt, collisionsAt, frameAt, pathIndexAt} from './timeline.js';

export const COLOURS = {
    background: 0xf3f4f6,
    robot: 0xaab2bd,
    contact: 0xe0242b,
    obstacle: 0x7b8794,
    person: 0xf28e2b,
    perceived: 0x4e79a7,
    path: 0x1f77b4,
    newPath: 0x2ca02c,
    oldPath: 0x9aa5b1,
    trace: 0x3b3b3b,
    grid: 0xc4c9d0,
};

/** Seconds a newly switched-in path is drawn in the "new path" colour. */
const NEW_PATH_TIME = 1.0;

/** The meshes that belong to \e link itself (not those of its child links). */
function linkMeshes(link) {
    const meshes = [];
    const visit = (o) => {
        for (const c of o.children) {
            if (c.isURDFJoint || c.isURDFLink) continue;
            if (c.isMesh) meshes.push(c);
            visit(c);
        }
    };
    visit(link);
    return meshes;
}

function shapeGeometry(shape) {
    switch (shape.type) {
    case 'sphere': return new THREE.SphereGeometry(shape.radius, 32, 16);
    case 'box': return new THREE.BoxGeometry(...shape.size);
    case 'cylinder': return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 24).rotateX(Math.PI / 2);
    default: return new THREE.BoxGeometry(...shape.size.map((s) => Math.max(s, 1e-3)));
    }
}

/** A polyline \e width pixels wide (WebGL's own lines are one pixel wide). */
function line(points, colour, width, resolution) {
    const geometry = new LineGeometry();
    const flat = [];
    for (const p of points.length > 1 ? points : [points[0], points[0]]) flat.push(p[0], p[1], p[2] ?? 0);
    geometry.setPositions(flat);
    const material = new LineMaterial({color: colour, linewidth: width, transparent: true, opacity: 1});
    material.resolution.copy(resolution);
    return new Line2(geometry, material);
}

export class Pane {
    /**
     * \e replay: parseReplay()'s object; \e robotUrl: where the server serves its URDF folder
     * (`/robot/ID/urdf/`), \e packageUrl: its package:// resolver (`/robot/ID/package/`).
     */
    constructor(container, replay, {robotUrl, packageUrl, width, height}) {
        this.replay = replay;
        this.container = container;
        this.layers = {robot: true, obstacles: true, perceived: true, paths: true, trace: true, grid: true};
        this.errors = [];
        this.warnings = [];
        this.renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
        this.renderer.setPixelRatio(1);
        this.renderer.setSize(width, height);
        this.resolution = new THREE.Vector2(width, height);
        container.appendChild(this.renderer.domElement);
        this.scene = new THREE.Scene();
        this.scene.background = new THREE.Color(COLOURS.background);
        this.camera = new THREE.PerspectiveCamera(45, width / height, 0.01, 100);
        this.camera.up.set(0, 0, 1);
        this.controls = new OrbitControls(this.camera, this.renderer.domElement);
        this.controls.addEventListener('change', () => this.render());

        this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.5));
        const sun = new THREE.DirectionalLight(0xffffff, 1.3);
        sun.position.set(2, -3, 5);
        this.scene.add(sun);

        // A grid of 0.1 m squares under the frames' tool positions (the workspace), and the base frame's axes.
        this.grid = new THREE.Group();
        const reach = new THREE.Box3(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 0));
        for (const f of replay.frames) if (f.tool) reach.expandByPoint(new THREE.Vector3(f.tool[0], f.tool[1], 0));
        const centre = reach.getCenter(new THREE.Vector3()).round();
        const size = 2 * Math.ceil(Math.max(...reach.getSize(new THREE.Vector3()).toArray()) / 2 + 0.5);
        const grid = new THREE.GridHelper(size, size * 10, COLOURS.grid, COLOURS.grid);
        grid.rotateX(Math.PI / 2);
        grid.position.set(centre.x, centre.y, 0);
        this.grid.add(grid, new THREE.AxesHelper(0.3));
        this.scene.add(this.grid);

        this.robotGroup = new THREE.Group();
        this.obstacleGroup = new THREE.Group();
        this.perceivedGroup = new THREE.Group();
        this.pathGroup = new THREE.Group();
        this.traceGroup = new THREE.Group();
        this.scene.add(this.robotGroup, this.obstacleGroup, this.perceivedGroup, this.pathGroup, this.traceGroup);
        this.obstacleMeshes = new Map();
        this.linkMaterials = new Map();
        this.highlighted = [];
        this.time = NaN;

        this.buildPaths();
        this.ready = this.loadRobot(robotUrl, packageUrl).catch((e) => {
            this.errors.push(e.message);
        });
    }

    async loadRobot(robotUrl, packageUrl) {
        const r = this.replay.robot;
        if (r.kind === 'point') {
            const sphere = new THREE.Mesh(new THREE.SphereGeometry(r.radius, 32, 16),
                                          new THREE.MeshStandardMaterial({color: COLOURS.robot, roughness: 0.6}));
            this.point = sphere;
            this.robotGroup.add(sphere);
            this.linkMaterials.set(r.baseLink || 'point', [sphere.material]);
            return;
        }
        if (r.kind !== 'urdf' && r.kind !== 'urdf_inline') {
            this.warnings.push(`the robot has no URDF (${r.source || r.kind}): only its paths and the obstacles are shown`);
            return;
        }
        let text = r.urdfText;
        if (r.kind === 'urdf') {
            const response = await fetch(robotUrl + encodeURIComponent(r.urdf.split('/').pop()));
            if (!response.ok) throw new Error(`the robot's URDF ${r.urdf} cannot be read (${await response.text()})`);
            text = await response.text();
        }
        const pending = [];
        const loader = new URDFLoader();
        loader.parseCollision = true;
        loader.packages = (name) => packageUrl + encodeURIComponent(name);
        loader.loadMeshCb = (path, manager, material, done) => {
            const ext = path.split('?')[0].split('.').pop().toLowerCase();
            pending.push(new Promise((resolve) => {
                const fail = (e) => {
                    const message = e && e.target && e.target.status ? `HTTP ${e.target.status}` : String(e && e.message || e);
                    this.errors.push(`mesh ${decodeURIComponent(path)} cannot be loaded (${message})`);
                    done(null, e);
                    resolve();
                };
                const ok = (object) => {
                    done(object);
                    resolve();
                };
                if (ext === 'stl') {
                    new STLLoader(manager).load(path, (g) => ok(new THREE.Mesh(g, material)), undefined, fail);
                } else if (ext === 'dae') {
                    new ColladaLoader(manager).load(path, (c) => ok(c.scene), undefined, fail);
                } else if (ext === 'obj') {
                    new OBJLoader(manager).load(path, ok, undefined, fail);
                } else {
                    fail(new Error(`unknown mesh type '.${ext}'`));
                }
            }));
        };
        const robot = loader.parse(text, robotUrl);
        await Promise.all(pending);
        // Collision geometry stands in when the URDF has no visuals (the models of shared/robots have none).
        let visuals = 0;
        robot.traverse((o) => { if (o.isURDFVisual && o.children.length) ++visuals; });
        robot.traverse((o) => { if (o.isURDFCollider) o.visible = visuals === 0; });
        for (const [name, link] of Object.entries(robot.links)) {
            const materials = [];
            for (const mesh of linkMeshes(link)) {
                mesh.material = new THREE.MeshStandardMaterial({color: COLOURS.robot, roughness: 0.55, metalness: 0.1});
                materials.push(mesh.material);
            }
            this.linkMaterials.set(name, materials);
        }
        for (const [name, value] of Object.entries(r.fixedJoints)) robot.setJointValue(name, value);
        this.robot = robot;
        this.robotGroup.add(robot);
        this.setJoints(this.replay.frames[0].q);
        // The replay's poses are in the frame of the model's base link.
        const base = robot.links[r.baseLink];
        if (base) {
            robot.updateMatrixWorld(true);
            const inverse = base.matrixWorld.clone().invert();
            robot.applyMatrix4(inverse);
        }
        if (this.errors.length) throw new Error(this.errors.join('; '));
    }

    setJoints(q) {
        if (this.robot) {
            this.replay.robot.joints.forEach((name, k) => this.robot.setJointValue(name, q[k]));
        } else if (this.point) {
            this.point.position.set(q[0], q[1] ?? 0, q[2] ?? 0);
        }
    }

    buildPaths() {
        const tool = this.replay.frames.map((f) => f.tool || [f.q[0], f.q[1] ?? 0, f.q[2] ?? 0]);
        this.toolPoints = tool;
        this.trace = line(tool, COLOURS.trace, 2, this.resolution);
        this.traceGroup.add(this.trace);
        this.pathLines = this.replay.paths.map((p) => {
            const points = p.tool.length ? p.tool : p.waypoints.map((w) => [w[0], w[1] ?? 0, w[2] ?? 0]);
            const l = line(points, COLOURS.path, 3, this.resolution);
            l.visible = false;
            this.pathGroup.add(l);
            return l;
        });
    }

    /** Points the camera, from the front right and above, at the robot, its tool path, the spawned obstacles and
        the obstacles of the true scene at \e t that are smaller than 2 m (not a floor or a wall) and within 1.5 m of
        the base (horizontally). */
    frameView(t) {
        const box = new THREE.Box3();
        box.expandByObject(this.robotGroup);
        for (const p of this.toolPoints) box.expandByPoint(new THREE.Vector3(...p));
        for (const s of this.replay.spawns) box.expandByPoint(new THREE.Vector3(...s.position));
        const frame = frameAt(this.replay, t);
        for (const o of frame.obstacles) {
            const shape = o.scene === 'true' && shapeAt(this.replay, o.scene, o.id, frame.t);
            if (!shape) continue;
            const extent = Math.max(2 * shape.radius + shape.length, ...shape.size);
            if (extent < 2 && Math.hypot(o.position[0], o.position[1]) < 1.5) box.union(new THREE.Box3().setFromCenterAndSize(new THREE.Vector3(...o.position),
                                                                            new THREE.Vector3(extent, extent, extent)));
        }
        if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
        const sphere = box.getBoundingSphere(new THREE.Sphere());
        const radius = Math.max(0.3, sphere.radius);
        const fov = THREE.MathUtils.degToRad(this.camera.fov) / 2;
        const distance = 1.15 * radius / Math.sin(Math.min(fov, fov * this.camera.aspect));
        const direction = new THREE.Vector3(1.0, -1.25, 0.75).normalize();
        this.camera.position.copy(sphere.center).addScaledVector(direction, distance);
        this.controls.target.copy(sphere.center);
        this.controls.update();
    }

    obstacleMesh(scene, id, t, human) {
        const shape = shapeAt(this.replay, scene, id, t) || {type: 'sphere', radius: 0.05, length: 0, size: [0.1, 0.1, 0.1]};
        const key = `${scene}/${id}`;
        let entry = this.obstacleMeshes.get(key);
        if (!entry || entry.shape !== shape) {
            if (entry) entry.mesh.parent.remove(entry.mesh);
            let material;
            if (scene === 'perceived') {
                material = new THREE.MeshBasicMaterial({color: COLOURS.perceived, wireframe: true, transparent: true,
                                                        opacity: 0.35});
            } else {
                material = new THREE.MeshStandardMaterial({color: human ? COLOURS.person : COLOURS.obstacle,
                                                           roughness: 0.7, transparent: true, opacity: 0.85});
            }
            const mesh = new THREE.Mesh(shapeGeometry(shape), material);
            mesh.userData = {id, scene, human};
            (scene === 'perceived' ? this.perceivedGroup : this.obstacleGroup).add(mesh);
            entry = {mesh, shape};
            this.obstacleMeshes.set(key, entry);
        }
        return entry.mesh;
    }

    /** Shows the episode at time \e t. */
    setTime(t) {
        this.time = t;
        const frame = frameAt(this.replay, t);
        this.setJoints(frame.q);
        const seen = new Set();
        const touching = new Set(collisionsAt(this.replay, t).map((c) => c.obstacle));
        for (const o of frame.obstacles) {
            const mesh = this.obstacleMesh(o.scene, o.id, frame.t, o.human);
            seen.add(mesh);
            mesh.position.set(...o.position);
            mesh.quaternion.set(o.quaternion[1], o.quaternion[2], o.quaternion[3], o.quaternion[0]);
            if (o.scene === 'true') {
                mesh.material.color.set(touching.has(o.id) ? COLOURS.contact : o.human ? COLOURS.person : COLOURS.obstacle);
            }
        }
        for (const {mesh} of this.obstacleMeshes.values()) mesh.visible = seen.has(mesh);

        const current = pathIndexAt(this.replay, t);
        this.pathLines.forEach((l, k) => {
            l.visible = k <= current && this.replay.paths[k].t <= t + 1e-9 || k === 0;
            const fresh = k === current && k > 0 && t - this.replay.paths[k].t < NEW_PATH_TIME;
            l.material.color.set(k === current ? (fresh ? COLOURS.newPath : COLOURS.path) : COLOURS.oldPath);
            l.material.opacity = k === current ? 1 : 0.5;
            l.material.linewidth = k === current ? 3.5 : 1.5;
        });

        // The executed tool path up to this frame: the first (index) segments of the whole trace.
        this.trace.geometry.instanceCount = Math.max(0, this.replay.frames.indexOf(frame));

        this.highlighted = collidingLinksAt(this.replay, t);
        for (const [name, materials] of this.linkMaterials) {
            const hit = this.highlighted.includes(name) || (this.point && this.highlighted.length > 0);
            for (const m of materials) {
                m.color.set(hit ? COLOURS.contact : COLOURS.robot);
                if (m.emissive) m.emissive.set(hit ? 0x5a0000 : 0x000000);
            }
        }
        this.render();
    }

    setLayer(name, visible) {
        this.layers[name] = visible;
        const groups = {robot: this.robotGroup, obstacles: this.obstacleGroup, perceived: this.perceivedGroup,
                        paths: this.pathGroup, trace: this.traceGroup, grid: this.grid};
        groups[name].visible = visible;
        this.render();
    }

    /** The colour of a link's material now (for the tests), or null. */
    linkColour(name) {
        const materials = this.linkMaterials.get(name);
        return materials && materials.length ? '#' + materials[0].color.getHexString() : null;
    }

    resize(width, height) {
        this.renderer.setSize(width, height);
        this.resolution.set(width, height);
        this.camera.aspect = width / height;
        this.camera.updateProjectionMatrix();
        this.render();
    }

    render() {
        this.renderer.render(this.scene, this.camera);
    }
}
