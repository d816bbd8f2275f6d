// One message for the user (a bad file, an export, sharing): plain words first, the technical
// detail (file, line, what the reader expected) under them, and an action when there is one
// (a cut-off file: "Open its N whole frames").
export function MessageBar({ message, onClose }) {
  if (!message) return null;
  return (
    <div
      className={`message message-${message.tone}`}
      role={message.tone === 'bad' ? 'alert' : 'status'}
      data-testid="message"
    >
      <div className="message-body">
        <pre>{message.text}</pre>
        {message.detail && (
          <pre className="message-detail" data-testid="message-detail">
            {message.detail}
          </pre>
        )}
        {message.action && (
          <button type="button" className="small-button message-action" onClick={message.action.run}>
            {message.action.label}
          </button>
        )}
      </div>
      <button type="button" className="icon-button" aria-label="Dismiss message" onClick={onClose}>
        ✕
      </button>
    </div>
  );
}
