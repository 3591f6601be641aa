// Loads lipcart's .gltf/.glb with three.js's own GLTFLoader (client/web/node_modules) in Node,
// as a third-party reader: node names, one translation track per marker, and every 5th key
// frame compared against the same run's CSV (mm = m * 1000).
// Usage: node gltf_three_check.mjs CLIENT_WEB_DIR FILE.(gltf|glb) FILE.csv
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import path from 'node:path';

const [webDir, file, csvFile] = process.argv.slice(2);
// three's FileLoader (used for the .gltf's data-URI buffer, through Node's fetch) reports
// progress with the browser's ProgressEvent, which Node lacks.
globalThis.ProgressEvent ??= class extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};
const { GLTFLoader } = await import(
  pathToFileURL(path.join(webDir, 'node_modules/three/examples/jsm/loaders/GLTFLoader.js')).href);

const lines = readFileSync(csvFile, 'utf8').trim().split('\n');
const header = lines[0].split(',');
const names = [];
for (let c = 1; c < header.length; c += 3) names.push(header[c].slice(0, -2));
const rows = lines.slice(1).map((l) => l.split(',').map(Number));

const bytes = readFileSync(file);
const data = file.toLowerCase().endsWith('.glb')
  ? bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength)
  : bytes.toString('utf8');
const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(data, '', resolve, reject));
const problems = [];
const root = gltf.scene.getObjectByName('lipcart_track');
if (!root) problems.push('no lipcart_track node');
const nodeNames = root ? root.children.map((c) => c.name) : [];
if (JSON.stringify(nodeNames) !== JSON.stringify(names)) problems.push('node names differ from the CSV');
const clip = gltf.animations[0];
const tracks = clip ? clip.tracks.filter((t) => t.name.endsWith('.position')) : [];
if (tracks.length !== names.length) problems.push(tracks.length + ' position tracks for ' + names.length + ' markers');
let worst = 0;
for (const t of tracks) {
  const m = names.indexOf(t.name.slice(0, -'.position'.length));
  if (m < 0) { problems.push('track ' + t.name + ' names no marker'); continue; }
  if (t.times.length !== rows.length) problems.push(t.name + ': ' + t.times.length + ' key frames');
  for (let f = 0; f < rows.length; f += 5) {
    if (Math.abs(t.times[f] - rows[f][0]) > 2e-6) problems.push(t.name + ' time ' + f);
    for (let a = 0; a < 3; ++a) worst = Math.max(worst, Math.abs(t.values[3 * f + a] * 1000 - rows[f][1 + 3 * m + a]));
  }
}
if (worst > 1e-3) problems.push('positions differ from the CSV by up to ' + worst + ' mm');
for (const p of problems) console.error('gltf_three_check: ' + p);
console.log('gltf_three_check: ' + file + ': three.js GLTFLoader read ' + nodeNames.length + ' nodes, ' +
  tracks.length + ' tracks; worst error ' + worst.toExponential(2) + ' mm' + (problems.length ? '' : ', matches'));
process.exit(problems.length ? 1 : 0);
