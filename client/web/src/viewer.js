// lipcart browser viewer: plays a marker track (.json, .gltf, .glb) in sync with its .wav.
// The audio element's clock drives the frame index (frame = round(t * rate)), so picture and
// sound cannot drift; without audio a wall clock stands in. Bundled into the classic script
// dist/viewer.js (npm run build), so it also runs from file://, where Chrome blocks modules.
//
// URL parameters (http only; file:// pages use the file pickers):
//   track=URL  audio=URL  t=SECONDS (start time)  paused=1 (stay paused at t)
//   az=DEG el=DEG (initial camera azimuth and elevation; 0 0 = from the front)
// When a frame has been drawn, <body> gets data-state="ready" and data-frame / data-time, so
// tests can wait for it; load errors set data-state="error" and show the message.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { parseTrack } from './track.js';

const MARKER_COLOR = 0xff2d55; // the test counts pixels of this colour (tests/web)
const OUTER_LIP_COLOR = 0x4fc3f7;
const INNER_LIP_COLOR = 0xffd54f;
const OUTER_LIP = ['LipCornerR', 'UpperLipOuter2R', 'UpperLipOuter1R', 'UpperLipCenter', 'UpperLipOuter1L',
  'UpperLipOuter2L', 'LipCornerL', 'LowerLipOuter2L', 'LowerLipOuter1L', 'LowerLipCenter', 'LowerLipOuter1R',
  'LowerLipOuter2R'];
const INNER_LIP = ['LipCornerR', 'UpperLipInner2R', 'UpperLipInner1R', 'UpperLipInnerCenter', 'UpperLipInner1L',
  'UpperLipInner2L', 'LipCornerL', 'LowerLipInner2L', 'LowerLipInner1L', 'LowerLipInnerCenter', 'LowerLipInner1R',
  'LowerLipInner2R'];

const $ = (id) => document.getElementById(id);

class Viewer {
  constructor(container) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x15171c);
    this.camera = new THREE.PerspectiveCamera(30, 1, 1, 5000);
    this.camera.position.set(0, 10, 420);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.draw());
    this.track = null;
    this.frame = -1;
    this.container = container;
    window.addEventListener('resize', () => this.resize());
    this.resize();
  }

  resize() {
    const w = this.container.clientWidth || window.innerWidth;
    const h = this.container.clientHeight || window.innerHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.draw();
  }

  setTrack(track) {
    if (this.group) this.scene.remove(this.group);
    this.track = track;
    this.group = new THREE.Group();
    const n = track.names.length;
    const sphere = new THREE.SphereGeometry(1.6, 12, 8); // mm
    this.markers = new THREE.InstancedMesh(sphere, new THREE.MeshBasicMaterial({ color: MARKER_COLOR }), n);
    this.group.add(this.markers);
    this.contours = [];
    for (const [names, color] of [[OUTER_LIP, OUTER_LIP_COLOR], [INNER_LIP, INNER_LIP_COLOR]]) {
      const index = names.map((name) => track.names.indexOf(name));
      if (index.some((i) => i < 0)) continue; // not a lipcart face: markers only
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * index.length), 3));
      const line = new THREE.LineLoop(geometry, new THREE.LineBasicMaterial({ color }));
      this.contours.push({ line, index });
      this.group.add(line);
    }
    this.scene.add(this.group);
    // Aim at the first frame's centre: lipcart's head frame has y up and the face towards +z.
    const box = new THREE.Box3();
    const p = new THREE.Vector3();
    for (let m = 0; m < n; ++m) {
      p.fromArray(track.positions, 3 * m);
      if (Number.isFinite(p.x + p.y + p.z)) box.expandByPoint(p);
    }
    const centre = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());
    const size = box.isEmpty() ? 200 : box.getSize(new THREE.Vector3()).length();
    this.controls.target.copy(centre);
    // Front view, turned by the optional ?az= (degrees about the vertical, + = towards the
    // speaker's left) and ?el= (degrees up).
    const params = new URLSearchParams(window.location.search);
    const az = THREE.MathUtils.degToRad(Number(params.get('az') || 0));
    const el = THREE.MathUtils.degToRad(Number(params.get('el') || 0));
    const d = 1.8 * size;
    this.camera.position.set(centre.x + d * Math.cos(el) * Math.sin(az), centre.y + d * Math.sin(el),
      centre.z + d * Math.cos(el) * Math.cos(az));
    this.controls.update();
    this.frame = -1;
    this.showFrame(0);
  }

  showFrame(frame) {
    const t = this.track;
    if (!t) return;
    frame = Math.max(0, Math.min(t.frameCount - 1, frame));
    this.frame = frame;
    const width = 3 * t.names.length;
    const base = frame * width;
    const matrix = new THREE.Matrix4();
    for (let m = 0; m < t.names.length; ++m) {
      const x = t.positions[base + 3 * m], y = t.positions[base + 3 * m + 1], z = t.positions[base + 3 * m + 2];
      if (Number.isFinite(x + y + z)) matrix.makeTranslation(x, y, z);
      else matrix.makeScale(0, 0, 0); // a gap: hide the marker
      this.markers.setMatrixAt(m, matrix);
    }
    this.markers.instanceMatrix.needsUpdate = true;
    for (const { line, index } of this.contours) {
      const attr = line.geometry.getAttribute('position');
      index.forEach((m, i) => attr.setXYZ(i, t.positions[base + 3 * m], t.positions[base + 3 * m + 1],
        t.positions[base + 3 * m + 2]));
      attr.needsUpdate = true;
      line.geometry.computeBoundingSphere();
    }
    this.draw();
  }

  draw() {
    this.renderer.render(this.scene, this.camera);
  }
}

// The clock: the audio element when there is audio, else performance.now().
class Clock {
  constructor(audio) {
    this.audio = audio;
    this.hasAudio = false;
    this.playing = false;
    this.offset = 0; // seconds, for the wall clock
    this.startedAt = 0;
    this.seekTarget = 0;
  }
  time() {
    // While a seek is pending the element may still report the old position.
    if (this.hasAudio) return this.audio.seeking ? this.seekTarget : this.audio.currentTime;
    return this.playing ? this.offset + (performance.now() - this.startedAt) / 1000 : this.offset;
  }
  seek(t) {
    this.seekTarget = t;
    if (this.hasAudio) this.audio.currentTime = t;
    this.offset = t;
    this.startedAt = performance.now();
  }
  play() {
    this.playing = true;
    this.startedAt = performance.now();
    if (this.hasAudio) return this.audio.play().catch((e) => setStatus('audio: ' + e.message));
    return Promise.resolve();
  }
  pause() {
    this.offset = this.time();
    this.playing = false;
    if (this.hasAudio) this.audio.pause();
  }
}

function setStatus(text, isError) {
  $('status').textContent = text;
  if (isError) {
    document.body.dataset.state = 'error';
    console.error('lipcart viewer: ' + text);
  }
}

function main() {
  const viewer = new Viewer($('view'));
  const audio = $('audio');
  const clock = new Clock(audio);
  const params = new URLSearchParams(window.location.search);
  const startTime = Number(params.get('t') || 0);
  const stayPaused = params.get('paused') === '1';
  let duration = 0;

  const update = () => {
    if (!viewer.track) return;
    const t = Math.max(0, clock.time());
    const frame = Math.round(t * viewer.track.rate);
    if (frame !== viewer.frame) viewer.showFrame(frame);
    const phone = viewer.track.phones.find((p) => p.start <= t && t < p.end);
    $('time').textContent = t.toFixed(2) + ' / ' + duration.toFixed(2) + ' s  frame ' + viewer.frame +
      (phone ? '  /' + phone.phone + '/' : '');
    $('scrub').value = String(duration > 0 ? t / duration : 0);
    document.body.dataset.frame = String(viewer.frame);
    document.body.dataset.time = t.toFixed(3);
    if (!clock.hasAudio && clock.playing && t >= duration) clock.pause();
  };
  const loop = () => {
    update();
    if (clock.playing && !(clock.hasAudio && audio.paused)) requestAnimationFrame(loop);
    else setPlaying(false);
  };
  const setPlaying = (on) => {
    $('play').textContent = on ? 'Pause' : 'Play';
  };
  const togglePlay = () => {
    if (!viewer.track) return;
    if (clock.playing && !(clock.hasAudio && audio.paused)) {
      clock.pause();
      setPlaying(false);
      update();
    } else {
      if (clock.time() >= duration - 1e-3) clock.seek(0);
      clock.play().then(() => {
        setPlaying(true);
        requestAnimationFrame(loop);
      });
    }
  };

  const onTrack = (name, data) => {
    try {
      const track = parseTrack(name, data);
      viewer.setTrack(track);
      duration = Math.max(duration, (track.frameCount - 1) / track.rate);
      setStatus(name + ': ' + track.frameCount + ' frames x ' + track.names.length + ' markers at ' +
        track.rate.toFixed(3) + ' Hz');
      return true;
    } catch (e) {
      setStatus(name + ': ' + e.message, true);
      return false;
    }
  };
  // The audio element becomes the clock as soon as it has a source: before its metadata is
  // in, currentTime is the "default playback start position" (HTML spec), so seeking and the
  // frame shown work at once, and play() starts the picture only when the sound starts.
  const onAudio = (url) => {
    const t = clock.time();
    const wasPlaying = clock.playing;
    if (wasPlaying) clock.pause();
    audio.onloadedmetadata = () => {
      duration = Math.max(duration, audio.duration || 0);
      document.body.dataset.audio = 'loaded';
      update();
    };
    audio.onerror = () => {
      clock.hasAudio = false; // back to the wall clock
      setStatus('the audio could not be loaded or decoded', true);
    };
    audio.src = url;
    clock.hasAudio = true;
    clock.seek(t);
    document.body.dataset.audio = 'attached';
    if (wasPlaying) clock.play().then(() => requestAnimationFrame(loop));
  };
  const ready = () => {
    clock.seek(startTime);
    update();
    if (document.body.dataset.state !== 'error') document.body.dataset.state = 'ready';
    if (!stayPaused && params.get('track')) togglePlay();
  };

  $('play').addEventListener('click', togglePlay);
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target.tagName !== 'INPUT') {
      e.preventDefault();
      togglePlay();
    }
  });
  $('scrub').addEventListener('input', () => {
    clock.seek(Number($('scrub').value) * duration);
    update();
  });
  audio.addEventListener('seeked', update);
  $('track-file').addEventListener('change', (e) => {
    const file = e.target.files[0];
    if (!file) return;
    const reader = new FileReader();
    reader.onload = () => {
      if (onTrack(file.name, reader.result)) ready();
    };
    reader.readAsArrayBuffer(file);
  });
  $('audio-file').addEventListener('change', (e) => {
    const file = e.target.files[0];
    if (file) onAudio(URL.createObjectURL(file));
  });

  const trackUrl = params.get('track');
  const audioUrl = params.get('audio');
  if (!trackUrl) {
    document.body.dataset.state = 'waiting';
    setStatus(window.location.protocol === 'file:'
      ? 'Open a track (.json, .gltf, .glb) and its .wav with the buttons above.'
      : 'Open a track and its .wav, or pass ?track=URL&audio=URL.');
    return;
  }
  if (window.location.protocol === 'file:') {
    setStatus('From file:// the browser cannot fetch ' + trackUrl + '; open it with the buttons above.', true);
    return;
  }
  document.body.dataset.state = 'loading';
  fetch(trackUrl)
    .then((r) => {
      if (!r.ok) throw new Error('HTTP ' + r.status);
      return r.arrayBuffer();
    })
    .then((data) => {
      if (!onTrack(trackUrl, data)) return;
      ready();
      if (audioUrl) onAudio(audioUrl);
    })
    .catch((e) => setStatus(trackUrl + ': ' + e.message, true));
}

window.addEventListener('DOMContentLoaded', main);
