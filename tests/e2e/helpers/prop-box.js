// The e2e tests' moving box: the prop generator's carried box (core/demo/prop-scenes.js) moved
// 1.5 m to the demo dancers' side, written as a GLB by the project's own writer.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { makePropScene } from '../../../core/demo/prop-scenes.js';
import { writePropGLB } from '../../../core/formats/prop-gltf-write.js';

export function boxFile() {
  const [box] = makePropScene('carry').props;
  for (let f = 0; f < box.frameCount; f++) box.pose[f * 12 + 9] += 1.5;
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'duet-e2e-props-')), 'box.glb');
  fs.writeFileSync(file, writePropGLB(box));
  return file;
}
