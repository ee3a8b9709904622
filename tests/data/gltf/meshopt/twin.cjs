// twin.cjs IN.gltf OUT.gltf — writes OUT.gltf + OUT.bin: IN.gltf with every
// EXT_meshopt_compression view decoded by meshoptimizer's own decoder (npm meshoptimizer, from
// the node_modules beside this script) into one plain buffer (make.sh).
const fs = require('fs');
const path = require('path');
const MeshoptDecoder = require(path.join(__dirname, 'node_modules/meshoptimizer/meshopt_decoder.cjs'));
(async () => {
  await MeshoptDecoder.ready;
  const [input, output] = process.argv.slice(2);
  const doc = JSON.parse(fs.readFileSync(input, 'utf8'));
  const dir = path.dirname(input);
  const buffers = doc.buffers.map(b => b.uri ? fs.readFileSync(path.join(dir, b.uri)) : null);
  const parts = [];
  let size = 0;
  for (const v of doc.bufferViews) {
    let bytes;
    const c = v.extensions && v.extensions.EXT_meshopt_compression;
    if (c) {
      bytes = new Uint8Array(c.count * c.byteStride);
      const src = buffers[c.buffer].subarray(c.byteOffset || 0, (c.byteOffset || 0) + c.byteLength);
      MeshoptDecoder.decodeGltfBuffer(bytes, c.count, c.byteStride, src, c.mode, c.filter || 'NONE');
      delete v.extensions.EXT_meshopt_compression;
      if (Object.keys(v.extensions).length == 0) delete v.extensions;
    } else {
      bytes = buffers[v.buffer].subarray(v.byteOffset || 0, (v.byteOffset || 0) + v.byteLength);
    }
    while (size % 4) { parts.push(new Uint8Array(1)); size++; }
    v.buffer = 0; v.byteOffset = size;
    parts.push(bytes); size += bytes.length;
  }
  const bin = Buffer.concat(parts.map(p => Buffer.from(p)));
  const name = path.basename(output, '.gltf') + '.bin';
  fs.writeFileSync(path.join(path.dirname(output), name), bin);
  doc.buffers = [{ uri: name, byteLength: bin.length }];
  doc.extensionsUsed = (doc.extensionsUsed || []).filter(e => e != 'EXT_meshopt_compression');
  doc.extensionsRequired = (doc.extensionsRequired || []).filter(e => e != 'EXT_meshopt_compression');
  fs.writeFileSync(output, JSON.stringify(doc));
})();
