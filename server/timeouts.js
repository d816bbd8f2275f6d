// Connection-level limits and failures, as Fastify/Node options: how long a request, its
// headers and an idle connection may take, and the answer (in the API's error shape) when the
// HTTP parser or a timeout ends a request before any route saw it.
import http from 'node:http';

const CLIENT_ERRORS = {
  ERR_HTTP_REQUEST_TIMEOUT: [408, 'timeout', 'The request (headers and body) did not arrive in time.'],
  HPE_HEADER_OVERFLOW: [431, 'headers_too_large', 'The request headers are too large.'],
};

function clientErrorHandler(err, socket) {
  if (err.code === 'ECONNRESET' || socket.destroyed) return;
  const [status, error, detail] = CLIENT_ERRORS[err.code] || [
    400,
    'bad_request',
    `The request could not be parsed as HTTP/1.1 (${err.code || 'parse error'}).`,
  ];
  this.log.info({ code: err.code, status }, 'client error');
  const body = JSON.stringify({ error, detail });
  let answered = false;
  const answer = () => {
    if (answered) return;
    answered = true;
    if (socket.writable) {
      socket.end(
        `HTTP/1.1 ${status} ${http.STATUS_CODES[status]}\r\n` +
          'Content-Type: application/json; charset=utf-8\r\n' +
          `Content-Length: ${Buffer.byteLength(body)}\r\nConnection: close\r\n\r\n${body}`,
      );
    }
    // end() lets the answer reach the client; the socket goes when the client closes its side
    // (HTTP sockets are half-open) or after a second, whatever the client still sends.
    socket.once('end', () => socket.destroy());
    setTimeout(() => socket.destroy(), 1000).unref();
  };
  const inFlight = socket._httpMessage;
  // Bytes past a complete request's Content-Length parse as a broken next request while the
  // first one is still being answered: let that answer go out whole, then say what was wrong.
  if (inFlight && !inFlight.writableFinished && inFlight.req?.complete && err.code !== 'ERR_HTTP_REQUEST_TIMEOUT') {
    inFlight.once('finish', answer);
    inFlight.once('close', answer);
    return;
  }
  if (inFlight?.headersSent) return void socket.destroy(); // too late for another status line
  answer();
}

/** Fastify constructor options for the timeouts (milliseconds; 0 switches one off). */
export function timeoutOptions({ requestTimeoutMs, headersTimeoutMs, idleTimeoutMs, keepAliveTimeoutMs }) {
  // Node refuses a headers timeout longer than the request timeout; the request one bounds both.
  const headersTimeout = requestTimeoutMs > 0 ? Math.min(headersTimeoutMs, requestTimeoutMs) : headersTimeoutMs;
  // Node looks for expired requests every connectionsCheckingInterval (30 s by default), which
  // would let a request outlive its timeout by that much.
  const shortest = Math.min(...[requestTimeoutMs, headersTimeout].filter((t) => t > 0), 120_000);
  return {
    requestTimeout: requestTimeoutMs,
    connectionTimeout: idleTimeoutMs,
    keepAliveTimeout: keepAliveTimeoutMs,
    http: { headersTimeout, connectionsCheckingInterval: Math.max(50, Math.min(1000, Math.floor(shortest / 4))) },
    clientErrorHandler,
  };
}

/**
 * The idle timeout is for clients that stop sending: a connection whose request has fully
 * arrived and is being worked on (a long read of a clip) is the server's silence, not the
 * client's, so it is kept; the read has its own time limit. Without this listener Node would
 * destroy every socket idle for connectionTimeout.
 */
export function keepBusyConnections(server) {
  server.on('timeout', (socket) => {
    const res = socket._httpMessage;
    if (res && !res.writableEnded && res.req?.complete) return; // re-armed by the answer's bytes
    socket.destroy();
  });
}
