// Track loading for the viewer: lipcart track JSON (core/include/lipcart/track_json.h) and
// glTF 2.0 (.gltf with an embedded buffer, or .glb) as lipcart exports them
// (core/include/lipcart/gltf.h). Both become one in-memory form:
//   {rate, names: [..], frameCount, positions: Float32Array(frameCount * names.length * 3) mm,
//    phones: [{phone, start, end}]}
// Parsing errors throw Error with a message naming the field.

export function parseTrackJson(text) {
  const doc = JSON.parse(text);
  if (doc.format !== 'lipcart-track') throw new Error('not a lipcart track: "format" is ' + JSON.stringify(doc.format));
  if (doc.version !== 1) throw new Error('track version ' + doc.version + '; this viewer reads version 1');
  if (doc.units !== 'mm') throw new Error('track units ' + JSON.stringify(doc.units) + ', expected "mm"');
  if (!(doc.rate_hz > 0)) throw new Error('track rate_hz ' + doc.rate_hz + ' is not positive');
  const names = doc.markers;
  const width = 3 * names.length;
  const frames = doc.frames;
  if (frames.length !== doc.frame_count) {
    throw new Error('frame_count ' + doc.frame_count + ' but ' + frames.length + ' frames');
  }
  const positions = new Float32Array(frames.length * width);
  for (let f = 0; f < frames.length; ++f) {
    const row = frames[f];
    if (row.length !== width) throw new Error('frame ' + f + ' has ' + row.length + ' numbers, expected ' + width);
    for (let c = 0; c < width; ++c) positions[f * width + c] = row[c] === null ? NaN : row[c];
  }
  return { rate: doc.rate_hz, names, frameCount: frames.length, positions, phones: doc.phones || [] };
}

const GLB_MAGIC = 0x46546c67;

function base64ToBytes(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

function floatAccessor(doc, buffer, index) {
  const a = doc.accessors[index];
  if (a.componentType !== 5126) throw new Error('glTF accessor ' + index + ' is not float');
  const view = doc.bufferViews[a.bufferView];
  const width = { SCALAR: 1, VEC3: 3 }[a.type];
  if (view.byteStride && view.byteStride !== 4 * width) throw new Error('glTF accessor ' + index + ' is interleaved');
  const offset = buffer.byteOffset + (view.byteOffset || 0) + (a.byteOffset || 0);
  // Copy: the offset into a .glb need not be 4-byte aligned relative to the ArrayBuffer.
  return new Float32Array(buffer.buffer.slice(offset, offset + 4 * width * a.count));
}

// .gltf text or .glb bytes (ArrayBuffer) -> track. Reads the first animation's translation
// channels: one marker per animated node, named after the node, sampled at its key frames.
export function parseGltf(data) {
  let doc, buffer;
  if (data instanceof ArrayBuffer && new DataView(data).getUint32(0, true) === GLB_MAGIC) {
    const dv = new DataView(data);
    const jsonLength = dv.getUint32(12, true);
    doc = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 20, jsonLength)));
    const binLength = dv.getUint32(20 + jsonLength, true);
    buffer = new Uint8Array(data, 28 + jsonLength, binLength);
  } else {
    const text = data instanceof ArrayBuffer ? new TextDecoder().decode(data) : data;
    doc = JSON.parse(text);
    const uri = doc.buffers[0].uri || '';
    const comma = uri.indexOf(';base64,');
    if (!uri.startsWith('data:') || comma < 0) throw new Error('glTF buffer is not an embedded base64 data URI');
    buffer = base64ToBytes(uri.slice(comma + 8));
  }
  if (!doc.animations || !doc.animations.length) throw new Error('glTF has no animation');
  const anim = doc.animations[0];
  const channels = anim.channels.filter((c) => c.target.path === 'translation');
  if (!channels.length) throw new Error('glTF animation has no translation channels');
  const times = floatAccessor(doc, buffer, anim.samplers[channels[0].sampler].input);
  const frameCount = times.length;
  const extras = (doc.asset && doc.asset.extras) || {};
  const rate = extras.rate_hz > 0 ? extras.rate_hz : frameCount > 1 ? (frameCount - 1) / times[frameCount - 1] : 60000 / 1001;
  const names = channels.map((c) => doc.nodes[c.target.node].name || 'node' + c.target.node);
  const width = 3 * names.length;
  const positions = new Float32Array(frameCount * width);
  channels.forEach((c, m) => {
    const out = floatAccessor(doc, buffer, anim.samplers[c.sampler].output);
    for (let f = 0; f < frameCount; ++f) {
      for (let a = 0; a < 3; ++a) positions[f * width + 3 * m + a] = out[3 * f + a] * 1000; // m -> mm
    }
  });
  return { rate, names, frameCount, positions, phones: [] };
}

// name: the file name (its extension picks the parser); data: text or ArrayBuffer.
export function parseTrack(name, data) {
  const lower = name.toLowerCase();
  if (lower.endsWith('.json')) {
    return parseTrackJson(typeof data === 'string' ? data : new TextDecoder().decode(data));
  }
  if (lower.endsWith('.gltf') || lower.endsWith('.glb')) return parseGltf(data);
  throw new Error(name + ': the viewer opens .json, .gltf and .glb tracks');
}
