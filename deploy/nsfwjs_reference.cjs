#!/usr/bin/env node
// The nsfwjs side of deploy/import_mobilenet.py, run by Node on the npm packages that
// deploy/install_deps.sh installs (nsfwjs 4.4.0 and @tensorflow/tfjs 4.22.0, pure-JS CPU
// backend). Nothing is fetched: both come from PREFIX/node_modules.
//
//   nsfwjs_reference.cjs PREFIX unpack OUTDIR
//     nsfwjs ships its MobileNetV2 as two UMD modules (dist/models/mobilenet_v2/model.min.js,
//     the Keras model.json as a JS object; group1-shard1of1.min.js, the weight shard as base64).
//     Writes them as a standard TensorFlow.js Layers model: OUTDIR/model.json and the shard
//     bytes OUTDIR/group1-shard1of1.bin, plus OUTDIR/package.json (the versions used).
//
//   nsfwjs_reference.cjs PREFIX features IMAGES.u8 COUNT ENDPOINT OUT.f32
//     The reference forward pass: loads the model through nsfwjs's own loader
//     (nsfwjs.load("MobileNetV2"), tfjs dequantising the uint8 shard) and runs nsfwjs's own
//     infer(image, ENDPOINT) (image.toFloat().div(255), no resize at 224 x 224) on COUNT
//     224 x 224 x 3 uint8 RGB images stored back to back in IMAGES.u8; writes the ENDPOINT
//     layer's outputs as float32, COUNT rows back to back.
"use strict";

const fs = require("fs");
const path = require("path");
const { createRequire } = require("module");

function fail(message) {
  process.stderr.write(`nsfwjs_reference: ${message}\n`);
  process.exit(2);
}

function packageRequire(prefix) {
  const manifest = path.join(prefix, "node_modules", "nsfwjs", "package.json");
  if (!fs.existsSync(manifest)) {
    fail(`${manifest} missing: nsfwjs is not installed under ${prefix} ` +
         "(deploy/install_deps.sh installs it)");
  }
  return createRequire(manifest);
}

function versions(prefix) {
  const version = (name) =>
    JSON.parse(fs.readFileSync(path.join(prefix, "node_modules", name, "package.json"))).version;
  return { nsfwjs: version("nsfwjs"), "@tensorflow/tfjs": version("@tensorflow/tfjs"),
           node: process.versions.node };
}

function unpack(prefix, outDir) {
  packageRequire(prefix);
  const modelDir = path.join(prefix, "node_modules", "nsfwjs", "dist", "models", "mobilenet_v2");
  const modelJson = require(path.join(modelDir, "model.min.js"));
  if (!modelJson.modelTopology || !Array.isArray(modelJson.weightsManifest)) {
    fail(`${modelDir}/model.min.js: no modelTopology/weightsManifest`);
  }
  fs.mkdirSync(outDir, { recursive: true });
  for (const group of modelJson.weightsManifest) {
    for (const shard of group.paths) {
      const base64 = require(path.join(modelDir, `${shard}.min.js`));
      if (typeof base64 !== "string") fail(`${modelDir}/${shard}.min.js: not a base64 string`);
      fs.writeFileSync(path.join(outDir, `${shard}.bin`), Buffer.from(base64, "base64"));
    }
    group.paths = group.paths.map((p) => `${p}.bin`);
  }
  fs.writeFileSync(path.join(outDir, "model.json"), JSON.stringify(modelJson));
  fs.writeFileSync(path.join(outDir, "package.json"), JSON.stringify(versions(prefix), null, 2));
}

async function features(prefix, imagesPath, countText, endpoint, outPath) {
  const req = packageRequire(prefix);
  const tf = req("@tensorflow/tfjs");
  const nsfwjs = req("nsfwjs");
  const count = Number(countText);
  const side = 224;
  const bytes = fs.readFileSync(imagesPath);
  if (!Number.isInteger(count) || count < 1 || bytes.length !== count * side * side * 3) {
    fail(`${imagesPath}: ${bytes.length} bytes is not COUNT=${countText} images of 224x224x3`);
  }
  await tf.setBackend("cpu");
  const model = await nsfwjs.load("MobileNetV2", { size: side, type: "layers" });
  const rows = [];
  for (let i = 0; i < count; ++i) {
    const pixels = bytes.subarray(i * side * side * 3, (i + 1) * side * side * 3);
    const image = tf.tensor3d(Int32Array.from(pixels), [side, side, 3], "int32");
    const output = model.infer(image, endpoint);
    rows.push(Float32Array.from(await output.data()));
    image.dispose();
    output.dispose();
  }
  const out = new Float32Array(rows.reduce((n, r) => n + r.length, 0));
  let offset = 0;
  for (const r of rows) {
    out.set(r, offset);
    offset += r.length;
  }
  fs.writeFileSync(outPath, Buffer.from(out.buffer));
  process.stdout.write(JSON.stringify({ backend: tf.getBackend(), dim: rows[0].length,
                                        versions: versions(prefix) }) + "\n");
}

async function main() {
  const [prefix, command, ...rest] = process.argv.slice(2);
  if (command === "unpack" && rest.length === 1) return unpack(prefix, rest[0]);
  if (command === "features" && rest.length === 4) return features(prefix, ...rest);
  fail("usage: nsfwjs_reference.cjs PREFIX unpack OUTDIR | " +
       "PREFIX features IMAGES.u8 COUNT ENDPOINT OUT.f32");
}

main().catch((error) => fail(error.stack || String(error)));
