// What a POSTed share may look like: a Fastify JSON schema for its shape, and limits on its
// depth, size and string lengths that a schema cannot express for the free-form parts
// (scene, settings, edits). The limits are checked before the schema, so a deeply nested
// document is refused with a reason instead of overflowing the stack later (JSON.stringify,
// the database, the answer).
import { ApiError } from './errors.js';

export const SHARE_LIMITS = {
  maxClips: 64,
  maxDepth: 32, // the editor's documents nest about 6 deep
  maxStringLength: 64 * 1024, // any string or key, except result.data (bounded by the body limit)
  maxValues: 2_000_000, // numbers, strings, ... in the whole document
  maxDocBytes: 16 * 1024 * 1024, // the stored JSON (the result's data is stored apart)
  maxNameLength: 1024, // scene.title and each of scene.files
};

const L = SHARE_LIMITS;
const tokenString = { type: 'string', minLength: 1, maxLength: 512 };

export const shareBodySchema = {
  type: 'object',
  required: ['scene'],
  additionalProperties: false,
  properties: {
    scene: {
      type: 'object',
      required: ['clips'],
      properties: {
        clips: {
          type: 'array',
          minItems: 1,
          maxItems: L.maxClips,
          items: { type: 'string', minLength: 1, maxLength: 64 },
        },
        files: { type: 'array', maxItems: L.maxClips, items: { type: 'string', maxLength: L.maxNameLength } },
        title: { type: 'string', maxLength: L.maxNameLength },
      },
    },
    clipTokens: { type: 'object', maxProperties: L.maxClips, additionalProperties: tokenString },
    settings: { type: 'object' },
    edits: { type: 'array' },
    result: {
      type: ['object', 'null'],
      required: ['encoding'], // (for an object; null is "no result")
      properties: {
        encoding: {}, // any value: the route answers unsupported_encoding for anything but f32-base64
        data: {}, // checked by the route (base64 of whole float32s)
        frames: { type: 'integer', minimum: 0 },
        vertices: { type: 'integer', minimum: 0 },
      },
    },
  },
};

/** A schema failure as the API's error: which part of the share is wrong and how. */
export function shareSchemaError(errors, dataVar) {
  const e = errors[0] || {};
  const where = `${dataVar}${e.instancePath || ''}`.replace(/\//g, '.');
  const extra =
    e.keyword === 'additionalProperty' || e.params?.additionalProperty
      ? ` (${JSON.stringify(e.params.additionalProperty)})`
      : '';
  return new ApiError(400, 'invalid_share', `${where} ${e.message || 'is not valid'}${extra}.`);
}

/**
 * Walks a parsed JSON value without recursion and throws an ApiError at the first limit it
 * passes: 400 too_deep, 400 string_too_long, 413 share_too_large. `skip(path)` exempts a value.
 */
export function checkJsonLimits(value, { skip = () => false } = {}) {
  // Entries are { v, depth, up, key }; a path is only spelled out for a message.
  const stack = [{ v: value, depth: 0, up: null, key: 'body' }];
  let values = 0;
  while (stack.length) {
    const e = stack.pop();
    const { v, depth } = e;
    if (++values > L.maxValues) {
      throw new ApiError(413, 'share_too_large', `The share holds more than ${L.maxValues} values.`);
    }
    if (typeof v === 'string') {
      if (v.length > L.maxStringLength && !skip(pathOf(e))) {
        throw new ApiError(400, 'string_too_long', `${pathOf(e)} is longer than ${L.maxStringLength} characters.`);
      }
    } else if (v !== null && typeof v === 'object') {
      if (depth >= L.maxDepth) {
        throw new ApiError(
          400,
          'too_deep',
          `The share nests deeper than ${L.maxDepth} levels (at ${shorten(pathOf(e))}).`,
        );
      }
      for (const key of Object.keys(v)) {
        if (key.length > L.maxStringLength) {
          throw new ApiError(
            400,
            'string_too_long',
            `A key in ${shorten(pathOf(e))} is longer than ${L.maxStringLength} characters.`,
          );
        }
        stack.push({ v: v[key], depth: depth + 1, up: e, key: Array.isArray(v) ? `[${key}]` : key });
      }
    }
  }
}

function pathOf(e) {
  const keys = [];
  for (let x = e; x; x = x.up) keys.push(x.key);
  return keys.reverse().join('.');
}

/** A path short enough for a message (the first levels, then how deep it went). */
function shorten(where) {
  const parts = where.split('.');
  return parts.length <= 6 ? where : `${parts.slice(0, 5).join('.')}... (${parts.length - 1} levels)`;
}
