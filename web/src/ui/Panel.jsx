// A titled section of the side panel.
export function Panel({ title, children }) {
  return (
    <section className="panel" aria-label={title}>
      <h2>{title}</h2>
      {children}
    </section>
  );
}
