// One message for the user (a bad file, an export, sharing): which file and what is wrong.
export function MessageBar({ message, onClose }) {
  if (!message) return null;
  return (
    <div className={`message message-${message.tone}`} role={message.tone === 'bad' ? 'alert' : 'status'} data-testid="message">
      <pre>{message.text}</pre>
      <button type="button" className="icon-button" aria-label="Dismiss message" onClick={onClose}>✕</button>
    </div>
  );
}
