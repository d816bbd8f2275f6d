// One error shape for every failure: { error: "<machine word>", detail: "<human text>" }.
// The client never sees a stack trace; unexpected errors are logged and answered with 500.
import { shownName } from './names.js';

/** The words of a 413: the limit and the setting that raises it (settings.js maxUploadMb). */
export const uploadTooLargeText = (maxUploadMb) =>
  `The upload is larger than the limit of ${maxUploadMb} MB (the server's MAX_UPLOAD_MB setting).`;

export class ApiError extends Error {
  /**
   * @param {number} statusCode HTTP status
   * @param {string} error short machine word, e.g. 'not_found'
   * @param {string} detail human-readable explanation
   * @param {object} [extra] more JSON fields for the body (e.g. { file, line })
   */
  constructor(statusCode, error, detail, extra) {
    super(detail);
    this.name = 'ApiError';
    this.statusCode = statusCode;
    this.error = error;
    this.detail = detail;
    this.extra = extra;
  }
}

export const notFound = (what, id) => new ApiError(404, 'not_found', `No ${what} with id "${id}".`);

const WORD_BY_STATUS = {
  400: 'bad_request',
  401: 'unauthorized',
  403: 'forbidden',
  404: 'not_found',
  405: 'method_not_allowed',
  406: 'not_acceptable',
  408: 'timeout',
  409: 'conflict',
  411: 'length_required',
  413: 'payload_too_large',
  414: 'uri_too_long',
  415: 'unsupported_media_type',
  422: 'unprocessable',
  429: 'rate_limited',
  431: 'headers_too_large',
  503: 'unavailable',
};

// A full disk or quota (files), a full database (SQLite).
const NO_SPACE = new Set(['ENOSPC', 'EDQUOT', 'SQLITE_FULL']);

/** Maps any thrown value to { statusCode, body }. */
export function toErrorResponse(err, { maxUploadMb } = {}) {
  if (err instanceof ApiError) {
    return { statusCode: err.statusCode, body: { error: err.error, detail: err.detail, ...err.extra } };
  }
  // The project's format reader (core/formats/errors.js).
  if (err && err.name === 'UnsupportedFormatError') {
    return { statusCode: 415, body: { error: 'unsupported_format', detail: err.message } };
  }
  if (err && err.name === 'FormatError') {
    return { statusCode: 400, body: formatErrorBody(err) };
  }
  const code = err && err.code;
  if (NO_SPACE.has(code)) {
    return {
      statusCode: 507,
      body: {
        error: 'insufficient_storage',
        detail: 'The server has no room to store this right now; nothing was kept. Try again later.',
      },
    };
  }
  if (code === 'FST_REQ_FILE_TOO_LARGE' || code === 'FST_ERR_CTP_BODY_TOO_LARGE') {
    return {
      statusCode: 413,
      body: { error: 'payload_too_large', detail: uploadTooLargeText(maxUploadMb) },
    };
  }
  if (code === 'FST_FILES_LIMIT' || code === 'FST_PARTS_LIMIT' || code === 'FST_FIELDS_LIMIT') {
    return { statusCode: 413, body: { error: 'too_many_parts', detail: 'Too many files or fields in one upload.' } };
  }
  if (code === 'FST_INVALID_MULTIPART_CONTENT_TYPE' || code === 'FST_ERR_CTP_INVALID_MEDIA_TYPE') {
    return {
      statusCode: 415,
      body: { error: 'unsupported_media_type', detail: 'Unsupported Content-Type for this route.' },
    };
  }
  const status = Number(err && err.statusCode);
  if (Number.isInteger(status) && status >= 400 && status < 500) {
    // Fastify's own client errors (bad JSON, validation, ...) have safe messages.
    return {
      statusCode: status,
      body: { error: WORD_BY_STATUS[status] || 'bad_request', detail: String(err.message || 'Bad request.') },
    };
  }
  return { statusCode: 500, body: { error: 'internal', detail: 'Internal server error.' } };
}

/** A FormatError as a JSON body: the reader's message with the file name and line. */
export function formatErrorBody(err) {
  const where = [err.file, err.line > 0 ? `line ${err.line}` : null].filter(Boolean).join(', ');
  const msg = String(err.message || 'malformed file');
  const detail = where && !msg.includes(String(err.file || '\u0000')) ? `${where}: ${msg}` : msg;
  // The reader uses line 0 for "no particular line" (binary files).
  return {
    error: 'malformed_file',
    detail: shownName(detail),
    file: err.file ? shownName(err.file) : null,
    line: err.line > 0 ? err.line : null,
  };
}

/** Installs the error handler and the 404 handler on a Fastify instance. */
export function installErrorHandlers(app, { maxUploadMb }) {
  app.setErrorHandler((err, request, reply) => {
    const { statusCode, body } = toErrorResponse(err, { maxUploadMb });
    if (statusCode === 507) request.log.warn({ code: err.code }, 'no space to store a write');
    else if (statusCode >= 500) request.log.error({ err }, 'request failed');
    else request.log.info({ status: statusCode, error: body.error }, 'request refused');
    if (err && err.headers && statusCode === 429) reply.headers(err.headers);
    reply.code(statusCode).type('application/json; charset=utf-8').send(body);
  });
  app.setNotFoundHandler((request, reply) => {
    reply
      .code(404)
      .send({ error: 'not_found', detail: `No route for ${request.method} ${request.url.split('?')[0]}.` });
  });
}
