// Runs a wasm32-wasip1 program under node's WASI (preview 1) and exits with its status:
// `node tests/cross/wasi.mjs program.wasm`.
import { readFile } from 'node:fs/promises';
import { WASI } from 'node:wasi';
import process from 'node:process';

const path = process.argv[2];
const wasi = new WASI({ version: 'preview1', args: [path], env: {}, returnOnExit: true });
const module = await WebAssembly.compile(await readFile(path));
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
process.exit(wasi.start(instance));
