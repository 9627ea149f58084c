// niff view's page script (cli/view/view.html; written into the page by cli/view.c).
// It loads the three.js modules the page carries, the GLB of niff export, and shows the
// scene, its animation, its node tree, its envelope, and the check findings and facts.
// window.niffView is the page's state and its test hooks (docs/cli.md, niff view).
'use strict';
(function () {
  const view = (window.niffView = {
    ready: false, // the scene is loaded and drawn once
    nodes: 0, // nodes of the file (as niff pose --json lists them)
    duration_s: 0, // the animation's length in seconds (0 without animation)
    errors: [], // load and render errors; empty when all went well
    frame: 0, // the frame shown
    frame_last: 0,
    seconds_per_frame: 0,
  });
  const consoleError = console.error.bind(console);
  console.error = function (...args) {
    view.errors.push(args.map(String).join(' '));
    consoleError(...args);
  };
  window.addEventListener('error', (e) => view.errors.push('error: ' + e.message));
  window.addEventListener('unhandledrejection', (e) =>
    view.errors.push('unhandled: ' + ((e.reason && e.reason.message) || e.reason)));

  const $ = (id) => document.getElementById(id);
  function bytesOf(id) {
    const s = atob($(id).textContent);
    const u = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return u;
  }
  const jsonOf = (id) => JSON.parse($(id).textContent);

  // The three.js modules, by their paths in the npm package, and what each imports. From a
  // file:// page they become blob: modules; a blob: URL is no base for a relative import, so
  // each module's import specifiers are pointed at the blob: URLs of what they name. The
  // modules themselves are unmodified (docs/decisions.md).
  const MODULES = {
    'build/three.core.js': {},
    'build/three.module.js': { './three.core.js': 'build/three.core.js' },
    'examples/jsm/utils/BufferGeometryUtils.js': { three: 'build/three.module.js' },
    'examples/jsm/utils/SkeletonUtils.js': { three: 'build/three.module.js' },
    'examples/jsm/loaders/GLTFLoader.js': {
      three: 'build/three.module.js',
      '../utils/BufferGeometryUtils.js': 'examples/jsm/utils/BufferGeometryUtils.js',
      '../utils/SkeletonUtils.js': 'examples/jsm/utils/SkeletonUtils.js',
    },
    'examples/jsm/controls/OrbitControls.js': { three: 'build/three.module.js' },
  };
  const moduleUrls = {};
  function moduleUrl(path) {
    if (moduleUrls[path]) return moduleUrls[path];
    const deps = MODULES[path];
    const src = new TextDecoder().decode(bytesOf('three:' + path)).replace(
      /(\bfrom\s*)(['"])([^'"\n]+)\2/g,
      (all, from, q, spec) => (Object.hasOwn(deps, spec) ? from + q + moduleUrl(deps[spec]) + q : all));
    moduleUrls[path] = URL.createObjectURL(new Blob([src], { type: 'text/javascript' }));
    return moduleUrls[path];
  }

  // Colours of the envelope views.
  const KIND_COLOR = {
    tri_group: [0.55, 0.55, 0.55],
    cluster: [0.2, 0.75, 0.85],
    full_weighted: [0.2, 0.7, 0.25],
    weighted: [0.95, 0.55, 0.1],
    morph: [0.8, 0.25, 0.8],
  };
  const KIND_LABEL = {
    full_weighted: 'FullWeighted', weighted: 'Weighted', morph: 'Morph',
    tri_group: 'rigid (TriGroup)', cluster: 'Cluster',
  };
  // 0 blue, 0.25 cyan, 0.5 green, 0.75 yellow, 1 red
  function ramp(w) {
    const t = Math.min(1, Math.max(0, w)) * 4, k = Math.min(3, Math.floor(t)), f = t - k;
    const stops = [[0, 0, 1], [0, 1, 1], [0, 1, 0], [1, 1, 0], [1, 0, 0]];
    return [0, 1, 2].map((i) => stops[k][i] + (stops[k + 1][i] - stops[k][i]) * f);
  }

  function nodeLabel(n) {
    return n.kind + '[' + n.index + ']' + (n.name ? ' "' + n.name + '"' : '');
  }

  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    for (const c of kids) e.append(c);
    return e;
  }

  function showFacts(info) {
    const rows = [
      ['NIFF', info.niff_version + ' (version 0x' + info.version.toString(16) + ', creator 0x' +
        info.creator.toString(16) + ', tool 0x' + info.tool.toString(16) + ')'],
      ['size', info.file_size + ' bytes'],
    ];
    for (const k in info.counts) if (info.counts[k]) rows.push([k.replace(/_/g, ' '), String(info.counts[k])]);
    for (const e of info.envelopes)
      rows.push(['envelope[' + e.index + ']', (e.name ? '"' + e.name + '": ' : '') +
        e.full_weighted_part_num + ' FullWeighted, ' + e.weighted_part_num + ' Weighted, ' +
        e.morph_part_num + ' Morph; ' + e.vertices + ' vertices, ' + e.envelope_tri_num + ' triangles']);
    for (const t of info.textures)
      rows.push(['tex[' + t.index + ']', (t.name ? '"' + t.name + '" ' : '') + t.width + 'x' + t.height +
        ', ' + t.images + ' image' + (t.images === 1 ? '' : 's')]);
    const table = el('table');
    for (const [k, v] of rows) table.append(el('tr', null, el('td', null, k), el('td', null, v)));
    const groups = el('details', null, el('summary', null, info.anim_groups.length + ' AnimGroups'));
    for (const g of info.anim_groups)
      groups.append(el('div', { class: 'group' }, 'anim_group[' + g.index + '] ' + (g.name ? '"' + g.name + '": ' : '') +
        g.anim_num + ' Anim, frames ' + (g.first_frame === null ? '-' : g.first_frame + '-' + g.last_frame) +
        ', frame_rate ' + g.frame_rate));
    $('facts').replaceChildren(table);
    if (info.anim_groups.length) $('facts').append(groups);
  }

  function showFindings(check) {
    const box = $('findings');
    box.replaceChildren(el('div', null, check.errors + ' error' + (check.errors === 1 ? '' : 's') + ', ' +
      check.warnings + ' warning' + (check.warnings === 1 ? '' : 's') +
      (check.truncated ? ' (the first ' + check.issues.length + ' shown; niff check --max-issues 0 for all)' : '')));
    for (const d of check.issues) {
      const off = d.offset === null ? '' : '0x' + d.offset.toString(16).padStart(6, '0') + ' ';
      box.append(el('div', { class: 'issue' }, el('span', { class: d.severity }, d.severity + ' ' + d.code),
        ' ' + off, el('span', { class: 'path' }, d.path), ': ' + d.message));
    }
  }

  function showNotes(report) {
    const box = $('notes');
    box.replaceChildren();
    if (!report.notes.length) box.append(el('div', null, 'none: everything exported as it is'));
    for (const n of report.notes) box.append(el('div', null, n));
    if (report.notes_total > report.notes.length)
      box.append(el('div', null, (report.notes_total - report.notes.length) + ' more'));
  }

  async function main() {
    const THREE = await import(moduleUrl('build/three.module.js'));
    const { GLTFLoader } = await import(moduleUrl('examples/jsm/loaders/GLTFLoader.js'));
    const { OrbitControls } = await import(moduleUrl('examples/jsm/controls/OrbitControls.js'));
    const info = jsonOf('niff-info'), check = jsonOf('niff-check');
    const report = jsonOf('niff-export'), envelope = jsonOf('niff-envelope');
    $('heading').textContent = info.file;
    showFacts(info);
    showFindings(check);
    showNotes(report);
    view.info = info;
    view.check = check;
    view.nodes = info.nodes.length;
    view.seconds_per_frame = report.seconds_per_frame;
    view.frame_last = report.frames.last;

    const glb = bytesOf('niff-glb');
    const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader().parse(glb.buffer, '', resolve, reject));

    // ---- nodes: the file's node ids are the glTF nodes 0 .. nodes-1 (niff export)
    const nodeObject = [];
    const meshObjects = []; // glTF mesh index -> its three.js meshes (one per primitive)
    gltf.scene.traverse((o) => {
      const a = gltf.parser.associations.get(o);
      if (!a) return;
      if (a.nodes !== undefined && a.nodes < view.nodes && !o.isMesh) nodeObject[a.nodes] = o;
      if (a.meshes !== undefined && o.isMesh) (meshObjects[a.meshes] ||= []).push(o);
    });
    // a node that holds a single-primitive mesh is that Mesh itself
    gltf.scene.traverse((o) => {
      const a = gltf.parser.associations.get(o);
      if (a && a.nodes !== undefined && a.nodes < view.nodes && nodeObject[a.nodes] === undefined)
        nodeObject[a.nodes] = o;
    });
    const children = info.nodes.map(() => []);
    for (const n of info.nodes) if (n.parent !== null) children[n.parent].push(n.id);

    // ---- the envelope data of each glTF mesh (cli/view.c, envelope_json)
    const meshJson = gltf.parser.json.meshes || [];
    for (const m of envelope.meshes) {
      const ex = (meshJson[m.gltf_mesh] || {}).extras || {};
      if (ex.niff_obj !== m.obj || ex.niff_shape !== m.shape)
        view.errors.push('glTF mesh ' + m.gltf_mesh + ' is not obj ' + m.obj + ' / shape ' + m.shape);
      for (const o of meshObjects[m.gltf_mesh] || [])
        if (o.geometry.attributes.position.count !== m.vertices)
          view.errors.push('glTF mesh ' + m.gltf_mesh + ': ' + o.geometry.attributes.position.count +
            ' vertices, the envelope data has ' + m.vertices);
    }
    function weightOf(m, v, node) {
      const p = m.parts[m.vertex_part[v]];
      if (p.kind === 'weighted') {
        const j = p.nodes.indexOf(node);
        return j < 0 ? 0 : p.weights[j * p.vertices + m.vertex_index[v]] || 0;
      }
      return p.nodes[0] === node ? 1 : 0;
    }
    // Does `node` (or a node under it) move vertex v? MorphPart: node1 sets the blend too.
    function moves(m, v, inSubtree) {
      const p = m.parts[m.vertex_part[v]];
      for (let j = 0; j < p.nodes.length; j++) {
        if (!inSubtree[p.nodes[j]]) continue;
        if (p.kind !== 'weighted' || p.weights[j * p.vertices + m.vertex_index[v]] > 0) return true;
      }
      return false;
    }

    // ---- renderer, scene, camera
    const canvas = $('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    const scene = new THREE.Scene();
    scene.add(gltf.scene);
    const background = new THREE.Color(0x30353d);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x404048, 1.6));
    const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
    const headlight = new THREE.DirectionalLight(0xffffff, 1.4);
    headlight.position.set(0.3, 0.4, 1);
    camera.add(headlight);
    scene.add(camera);
    gltf.scene.traverse((o) => { if (o.isMesh) o.frustumCulled = false; });

    const mixer = new THREE.AnimationMixer(gltf.scene);
    const clip = gltf.animations[0] || null;
    if (clip) mixer.clipAction(clip).play();
    view.duration_s = clip ? clip.duration : 0;
    let time = 0, playing = false, dirty = true; // dirty: draw at the next animation frame
    mixer.setTime(0);
    gltf.scene.updateMatrixWorld(true);

    const box = new THREE.Box3().setFromObject(gltf.scene, true);
    const center = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());
    const radius = box.isEmpty() ? 1 : Math.max(1e-6, box.getSize(new THREE.Vector3()).length() / 2);
    camera.near = radius / 100;
    camera.far = radius * 100;
    const dir = new THREE.Vector3(1, 0.7, 1.3).normalize();
    camera.position.copy(center).addScaledVector(dir, 1.15 * radius / Math.sin(THREE.MathUtils.degToRad(22.5)));
    camera.lookAt(center);
    const controls = new OrbitControls(camera, canvas);
    controls.target.copy(center);
    controls.update();

    // ---- shading: the export's materials, or an overlay of vertex colours
    const prims = []; // {mesh, material, env} for every primitive
    for (let k = 0; k < meshObjects.length; k++)
      for (const o of meshObjects[k] || [])
        prims.push({ mesh: o, material: o.material, env: envelope.meshes.find((m) => m.gltf_mesh === k) });
    const white = new Map(), overlay = new Map();
    let shading = 'material', selected = null, marker = null;
    // Flat white where the material draws: texels and vertices of alpha 0 in a blended or
    // masked material are not drawn (as niff render's alpha 0), an opaque material's are.
    function silhouetteMaterial(m) {
      const cut = m.transparent || m.alphaTest > 0;
      const s = new THREE.MeshBasicMaterial({
        color: 0xffffff, side: m.side, map: cut ? m.map : null, vertexColors: cut && m.vertexColors,
        opacity: cut ? m.opacity : 1, alphaTest: cut ? Math.max(m.alphaTest, 0.5 / 255) : 0,
      });
      s.onBeforeCompile = (shader) => {
        shader.fragmentShader = shader.fragmentShader.replace('#include <opaque_fragment>', 'gl_FragColor = vec4(1.0);');
      };
      s.customProgramCacheKey = () => 'niff-silhouette';
      return s;
    }
    function colours(m, fn) {
      const a = new Float32Array(3 * m.vertices);
      for (let v = 0; v < m.vertices; v++) a.set(fn(v), 3 * v);
      return new THREE.BufferAttribute(a, 3);
    }
    function apply() {
      const colourOf = {};
      let subtree = null;
      if (selected !== null) {
        subtree = new Uint8Array(view.nodes);
        const stack = [selected];
        while (stack.length) { const n = stack.pop(); subtree[n] = 1; stack.push(...children[n]); }
      }
      for (const env of envelope.meshes) {
        if (shading === 'parts')
          colourOf[env.gltf_mesh] = colours(env, (v) => KIND_COLOR[env.parts[env.vertex_part[v]].kind]);
        else if (shading === 'weights')
          colourOf[env.gltf_mesh] = colours(env, (v) => ramp(selected === null ? 0 : weightOf(env, v, selected)));
        else if (shading === 'material' && subtree)
          colourOf[env.gltf_mesh] = colours(env, (v) => (moves(env, v, subtree) ? [1, 0.8, 0.1] : [0.35, 0.37, 0.42]));
      }
      for (const p of prims) {
        const g = p.mesh.geometry;
        if (g.userData.niffColor === undefined) g.userData.niffColor = g.getAttribute('color') || null;
        if (shading === 'silhouette') {
          if (!white.has(p.mesh)) white.set(p.mesh, silhouetteMaterial(p.material));
          p.mesh.material = white.get(p.mesh);
          continue;
        }
        const c = p.env && colourOf[p.env.gltf_mesh];
        if (!c) {
          p.mesh.material = p.material;
          if (g.userData.niffColor) g.setAttribute('color', g.userData.niffColor); else g.deleteAttribute('color');
          continue;
        }
        g.setAttribute('color', c);
        if (!overlay.has(p.mesh)) {
          const Mat = g.getAttribute('normal') ? THREE.MeshLambertMaterial : THREE.MeshBasicMaterial;
          overlay.set(p.mesh, new Mat({ vertexColors: true, side: p.material.side }));
        }
        p.mesh.material = overlay.get(p.mesh);
      }
      scene.background = shading === 'silhouette' ? new THREE.Color(0x000000) : background;
      legend();
      dirty = true;
    }
    function legend() {
      const box = $('legend');
      box.replaceChildren();
      if (shading === 'parts') {
        const kinds = new Set();
        for (const m of envelope.meshes) for (const p of m.parts) kinds.add(p.kind);
        for (const k of Object.keys(KIND_LABEL)) {
          if (!kinds.has(k)) continue;
          const c = KIND_COLOR[k].map((x) => Math.round(255 * x)).join(',');
          box.append(el('div', null, el('i', { style: 'background: rgb(' + c + ')' }), KIND_LABEL[k]));
        }
      } else if (shading === 'weights') {
        box.append(el('div', null, selected === null ? 'select a node' : 'weight of ' + nodeLabel(info.nodes[selected])));
        box.append(el('div', null, '0 ', el('span', { class: 'ramp' }), ' 1'));
      }
    }

    // ---- the node tree
    const treeItem = [];
    function buildTree() {
      const ul = (ids) => {
        const list = el('ul');
        for (const id of ids) {
          const n = info.nodes[id];
          const label = el('span', { 'data-node': id }, el('span', { class: 'kind' }, n.kind + '[' + n.index + '] '),
            n.name || '(no name)');
          label.addEventListener('click', () => view.selectNode(selected === id ? null : id));
          treeItem[id] = label;
          const li = el('li', null, label);
          if (children[id].length) li.append(ul(children[id]));
          list.append(li);
        }
        return list;
      };
      $('tree').replaceChildren(ul(info.nodes.filter((n) => n.parent === null).map((n) => n.id)));
    }
    buildTree();
    view.selectNode = function (id) {
      if (selected !== null && treeItem[selected]) treeItem[selected].classList.remove('sel');
      if (marker) { marker.removeFromParent(); marker = null; }
      selected = id === null || id === undefined ? null : id;
      if (selected !== null) {
        if (treeItem[selected]) treeItem[selected].classList.add('sel');
        const o = nodeObject[selected];
        if (o) {
          marker = new THREE.Group();
          const s = radius * 0.12, inv = new THREE.Vector3(1, 1, 1);
          o.getWorldScale(inv);
          marker.scale.set(s / (inv.x || 1), s / (inv.y || 1), s / (inv.z || 1));
          const axes = new THREE.AxesHelper(1);
          axes.material.depthTest = false;
          axes.renderOrder = 10;
          marker.add(axes);
          const dot = new THREE.Mesh(new THREE.SphereGeometry(0.12, 12, 8),
            new THREE.MeshBasicMaterial({ color: 0xffcc22, depthTest: false }));
          dot.renderOrder = 10;
          marker.add(dot);
          o.add(marker);
        }
      }
      $('selected').textContent = selected === null ? '' : 'selected: ' + nodeLabel(info.nodes[selected]);
      apply();
    };

    // ---- animation
    const scrub = $('scrub'), play = $('play');
    scrub.max = String(view.frame_last);
    scrub.disabled = play.disabled = !clip;
    function showTime() {
      view.frame = view.seconds_per_frame > 0 ? Math.round(time / view.seconds_per_frame) : 0;
      scrub.value = String(view.frame);
      $('frame').textContent = 'frame ' + view.frame + ' / ' + view.frame_last;
      mixer.setTime(time);
      dirty = true;
    }
    function setPlaying(on) {
      playing = on && !!clip;
      play.textContent = playing ? '❚❚' : '▶';
    }
    play.addEventListener('click', () => setPlaying(!playing));
    scrub.addEventListener('input', () => { setPlaying(false); time = Number(scrub.value) * view.seconds_per_frame; showTime(); });
    $('shading').addEventListener('change', (e) => view.setShading(e.target.value));

    // ---- drawing
    let fixedSize = false, fixedCamera = false;
    function resize() {
      if (fixedSize) return;
      const r = $('stage').getBoundingClientRect();
      const w = Math.max(1, Math.floor(r.width)), h = Math.max(1, Math.floor(r.height));
      renderer.setSize(w, h, false);
      if (!fixedCamera) { camera.aspect = w / h; camera.updateProjectionMatrix(); }
      draw();
    }
    new ResizeObserver(resize).observe($('stage'));
    resize();
    function draw() {
      renderer.render(scene, camera);
      const gl = renderer.getContext();
      if (gl.isContextLost()) view.errors.push('the WebGL context was lost');
    }
    // Drawn when something changed (SwiftShader and laptops need not draw 60 still frames a second).
    let last = performance.now();
    controls.addEventListener('change', () => { dirty = true; });
    function tick(now) {
      const dt = (now - last) / 1000;
      last = now;
      if (playing && view.duration_s > 0) {
        time = (time + dt) % (view.duration_s + view.seconds_per_frame);
        if (time > view.duration_s) time = 0;
        showTime();
        dirty = true;
      }
      if (dirty) {
        dirty = false;
        draw();
      }
      requestAnimationFrame(tick);
    }

    // ---- test hooks
    view.setShading = function (mode, node) {
      if (!['material', 'parts', 'weights', 'silhouette'].includes(mode)) throw new Error('no shading ' + mode);
      shading = mode;
      $('shading').value = mode;
      if (node !== undefined) view.selectNode(node); else apply();
      draw();
    };
    view.setTime = function (frame) {
      setPlaying(false);
      time = Math.min(Math.max(0, frame), view.frame_last) * view.seconds_per_frame;
      showTime();
      draw();
    };
    view.play = () => setPlaying(true);
    view.pause = () => setPlaying(false);
    // view and projection: column-major 4x4, as niff render --json gives them
    view.setCamera = function (viewMatrix, projection) {
      fixedCamera = true;
      controls.enabled = false;
      const m = new THREE.Matrix4().fromArray(viewMatrix).invert();
      camera.matrixAutoUpdate = false;
      camera.matrix.copy(m);
      camera.matrix.decompose(camera.position, camera.quaternion, camera.scale);
      camera.updateMatrixWorld(true);
      camera.projectionMatrix.fromArray(projection);
      camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
      draw();
    };
    // the canvas alone at the top left, width x height CSS pixels = device pixels
    view.setSize = function (width, height) {
      fixedSize = true;
      document.body.classList.add('fixed');
      renderer.setPixelRatio(1);
      renderer.setSize(width, height, true);
      if (!fixedCamera) { camera.aspect = width / height; camera.updateProjectionMatrix(); }
      draw();
    };
    view.render = draw;

    apply();
    showTime();
    draw();
    $('status').textContent = '';
    view.ready = true;
    requestAnimationFrame(tick);
  }

  main().catch((e) => {
    view.errors.push('load: ' + ((e && e.message) || e));
    const s = $('status');
    s.textContent = 'niff view: ' + ((e && e.message) || e);
    s.classList.add('bad');
  });
})();
